#include "viewer/screen_program.h"
#include "glsl/emit.h"
#include "gl/gl_calls.h"
#include "gl/table_texture.h"
#include "driver.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <epoxy/gl.h>

namespace sdfc::viewer {

std::unique_ptr<ScreenProgram> ScreenProgram::build(const CompiledScene& scene, std::string* error) {
  auto start = std::chrono::steady_clock::now();
  std::unique_ptr<ScreenProgram> p(new ScreenProgram);
  try {
    // The panel shows the driver's log; the shader itself is one `sdfc compile --full-shader` away.
    p->program_ = gl::link_full_screen_program(scene.glsl, /*list_source=*/false);
  } catch (const std::exception& e) {
    *error = e.what();  // "sdfc::gl: fragment shader failed to compile: ..." with the driver's log
    return nullptr;
  }
  glGenVertexArrays(1, &p->vertex_array_);

  glUseProgram(p->program_);
  p->uniforms_ = scene.uniforms;
  for (const auto& u : scene.uniforms) {
    GLint loc = glGetUniformLocation(p->program_, u.name.c_str());
    if (loc < 0) continue;  // optimised out by the driver
    if (u.role == "tables") {
      continue;  // a texture, after the loop
    } else if (u.array_size > 0) {
      std::vector<float> values(u.default_value.begin(), u.default_value.end());
      GLsizei entries = static_cast<GLsizei>(std::min(values.size() / 3, u.array_size));
      if (entries > 0) glUniform3fv(loc, entries, values.data());
    } else if (u.type == "int") {
      glUniform1i(loc, u.default_value.empty() ? 0 : static_cast<GLint>(u.default_value[0]));
    } else if (u.role == "param") {
      p->slots_.push_back({Feed::Param, u.param, u.type == "vec3" ? 3 : 1, loc});
    } else if (u.name == kResolutionUniform) {
      p->slots_.push_back({Feed::Resolution, "", 2, loc});
    } else if (u.name == kCameraPositionUniform) {
      p->slots_.push_back({Feed::CameraPosition, "", 3, loc});
    } else if (u.name == kCameraTargetUniform) {
      p->slots_.push_back({Feed::CameraTarget, "", 3, loc});
    } else if (u.name == kCameraFovUniform) {
      p->slots_.push_back({Feed::CameraFov, "", 1, loc});
    }
  }
  try {
    p->table_texture_ = gl::create_program_table_texture(p->program_, scene.uniforms);
  } catch (const std::exception& e) {
    *error = e.what();
    glUseProgram(0);
    return nullptr;
  }
  glUseProgram(0);
  p->link_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return p;
}

ScreenProgram::~ScreenProgram() {
  if (table_texture_) glDeleteTextures(1, &table_texture_);
  if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
  if (program_) glDeleteProgram(program_);
}

void ScreenProgram::draw(const SceneState& state, const OrbitCamera& camera, int width, int height) const {
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glUseProgram(program_);
  glm::vec3 eye(camera.position()), target(camera.target());
  for (const auto& s : slots_) {
    switch (s.feed) {
      case Feed::Param: {
        const ParamControl* c = state.find(s.param);
        if (!c) break;
        if (s.components == 3) glUniform3f(s.location, c->value[0], c->value[1], c->value[2]);
        else glUniform1f(s.location, c->value[0]);
        break;
      }
      case Feed::Resolution:
        glUniform2f(s.location, static_cast<float>(width), static_cast<float>(height));
        break;
      case Feed::CameraPosition:
        glUniform3f(s.location, eye.x, eye.y, eye.z);
        break;
      case Feed::CameraTarget:
        glUniform3f(s.location, target.x, target.y, target.z);
        break;
      case Feed::CameraFov:
        glUniform1f(s.location, static_cast<float>(camera.fov));
        break;
    }
  }
  glBindVertexArray(vertex_array_);
  gl::bind_table_texture(table_texture_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  gl::bind_table_texture(0);
  glBindVertexArray(0);
  glUseProgram(0);
}

void ScreenProgram::set_uniform_values(const std::string& name, const std::vector<float>& values) const {
  auto it = std::find_if(uniforms_.begin(), uniforms_.end(), [&](const UniformInfo& u) { return u.name == name; });
  if (it == uniforms_.end()) throw std::invalid_argument("sdfc view: no uniform named " + name);
  GLint location = glGetUniformLocation(program_, name.c_str());
  if (location >= 0) gl::upload_uniform(program_, location, *it, std::vector<double>(values.begin(), values.end()));
}

}  // namespace sdfc::viewer
