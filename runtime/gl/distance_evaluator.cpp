#include "gl/distance_evaluator.h"
#include "gl/gl_calls.h"
#include "gl/table_texture.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <stdexcept>

namespace sdfc::gl {

namespace {

// The evaluator's own names (sdfcgl_) avoid the compiler's namespaces ("u_" + param name, "sdfc_" helpers and uniforms, and
// short temporaries), so no scene can declare something that collides with them.
const char* const kFragmentMain = R"(
uniform sampler2D sdfcgl_points;
layout(location = 0) out float sdfcgl_distance;
void main() {
  // Pixel centres sit at +0.5, so truncation gives the texel of this point.
  ivec2 c = ivec2(gl_FragCoord.xy);
  sdfcgl_distance = sceneSDF(texelFetch(sdfcgl_points, c, 0).xyz);
}
)";
// The same for the colour function of a scene with colour (spec/nodes.md, "Colour").
const char* const kColourFragmentMain = R"(
uniform sampler2D sdfcgl_points;
layout(location = 0) out vec4 sdfcgl_colour;
void main() {
  ivec2 c = ivec2(gl_FragCoord.xy);
  sdfcgl_colour = vec4(sceneColor(texelFetch(sdfcgl_points, c, 0).xyz), 0.0);
}
)";

}  // namespace

DistanceEvaluator::DistanceEvaluator(HeadlessContext& ctx, const std::string& snippet,
                                     const std::vector<UniformInfo>& uniforms, FieldOutput output)
    : ctx_(ctx), uniforms_(uniforms), components_(output == FieldOutput::Colour ? 4 : 1) {
  ctx_.require_current();
  clear_gl_errors();
  try {
    const std::string fragment_source = "#version 410 core\n" + snippet +
                                        (snippet.empty() || snippet.back() != '\n' ? "\n" : "") +
                                        (output == FieldOutput::Colour ? kColourFragmentMain : kFragmentMain);
    program_ = link_full_screen_program(fragment_source);
    check_gl("compiling the evaluator program");

    // The chunk is 1024x1024 points unless the driver's limits are smaller; smaller draws also keep
    // a heavy scene under a desktop GPU's watchdog.
    GLint max_texture = 0, max_renderbuffer = 0, max_viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport);
    width_ = std::min({1024, max_texture, max_renderbuffer, max_viewport[0]});
    height_ = std::min({1024, max_texture, max_renderbuffer, max_viewport[1]});
    if (width_ <= 0 || height_ <= 0) throw std::runtime_error("sdfc::gl: the driver reports no usable texture size");

    glGenVertexArrays(1, &vertex_array_);  // core profile draws need a VAO, even an empty one

    // Points as RGBA32F: exact floats, and 16-byte texels need no row alignment care. NEAREST and a
    // single level keep the texture complete without mipmaps (texelFetch ignores filtering anyway).
    glGenTextures(1, &points_texture_);
    glBindTexture(GL_TEXTURE_2D, points_texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width_, height_, 0, GL_RGBA, GL_FLOAT, nullptr);

    // Distances land in R32F: the shader's float is stored as is, NaN and Inf included.
    glGenTextures(1, &distance_texture_);
    glBindTexture(GL_TEXTURE_2D, distance_texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, components_ == 4 ? GL_RGBA32F : GL_R32F, width_, height_, 0, components_ == 4 ? GL_RGBA : GL_RED,
                 GL_FLOAT, nullptr);
    glBindTexture(GL_TEXTURE_2D, 0);
    check_gl("creating the point and distance textures");

    glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, distance_texture_, 0);
    const GLenum draw_buffer = GL_COLOR_ATTACHMENT0;
    glDrawBuffers(1, &draw_buffer);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("sdfc::gl: the R32F framebuffer is incomplete: " + framebuffer_status_name(status));
    check_gl("creating the framebuffer");

    const GLint sampler = glGetUniformLocation(program_, "sdfcgl_points");
    // A colour function may be one constant colour that never reads the point.
    if (sampler < 0 && components_ == 1) throw std::runtime_error("sdfc::gl: the points sampler is missing from the linked program");
    if (sampler >= 0) glProgramUniform1i(program_, sampler, 0);
    for (const auto& u : uniforms_) {
      if (u.role == "tables") continue;  // a texture, below
      // Arrays are addressed by their first element; the name alone means the same in GL.
      const GLint location = glGetUniformLocation(program_, u.name.c_str());
      if (location < 0) continue;  // optimised out by the GL compiler: nothing reads it
      upload_uniform(program_, location, u, u.default_value);
    }
    table_texture_ = create_program_table_texture(program_, uniforms_);
    check_gl("setting the uniforms");
  } catch (...) {
    release();
    throw;
  }
}

DistanceEvaluator::~DistanceEvaluator() { release(); }

void DistanceEvaluator::release() noexcept {
  // Deleting names in whatever context happens to be current would free someone else's objects.
  if (!ctx_.make_current()) return;
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  if (table_texture_) glDeleteTextures(1, &table_texture_);
  if (distance_texture_) glDeleteTextures(1, &distance_texture_);
  if (points_texture_) glDeleteTextures(1, &points_texture_);
  if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
  if (program_) glDeleteProgram(program_);
  framebuffer_ = table_texture_ = distance_texture_ = points_texture_ = vertex_array_ = program_ = 0;
}

std::vector<glm::vec3> DistanceEvaluator::evaluate_colours(const std::vector<glm::vec3>& points) {
  if (components_ != 4) throw std::logic_error("sdfc::gl: evaluate_colours on an evaluator made for distances");
  const std::vector<float> rgba = evaluate(points);
  std::vector<glm::vec3> out(points.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]};
  return out;
}

bool DistanceEvaluator::set_uniform_values(const std::string& name, const std::vector<float>& values) {
  auto it = std::find_if(uniforms_.begin(), uniforms_.end(), [&](const UniformInfo& u) { return u.name == name; });
  if (it == uniforms_.end()) throw std::invalid_argument("sdfc::gl: no uniform named " + name);
  ctx_.require_current();
  const GLint location = glGetUniformLocation(program_, name.c_str());
  components_of(*it);  // an unsupported type is an error even when the uniform is inactive
  if (location < 0) return false;
  upload_uniform(program_, location, *it, std::vector<double>(values.begin(), values.end()));
  return true;
}

std::vector<float> DistanceEvaluator::evaluate(const std::vector<glm::vec3>& points) {
  std::vector<float> distances;
  if (points.empty()) return distances;
  ctx_.require_current();
  clear_gl_errors();
  distances.reserve(points.size());

  // State another user of the context may have changed, and that would alter the written floats or
  // which pixels get written: blending, dithering, tests, culling, read clamping, and pixel-store
  // offsets or buffers that would redirect the upload and read-back.
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_RASTERIZER_DISCARD);
  glDisable(GL_MULTISAMPLE);
  glDisable(GL_FRAMEBUFFER_SRGB);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  for (GLenum p : {GL_UNPACK_ROW_LENGTH, GL_UNPACK_SKIP_ROWS, GL_UNPACK_SKIP_PIXELS, GL_PACK_ROW_LENGTH,
                   GL_PACK_SKIP_ROWS, GL_PACK_SKIP_PIXELS})
    glPixelStorei(p, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);

  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glUseProgram(program_);
  glBindVertexArray(vertex_array_);
  bind_table_texture(table_texture_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, points_texture_);
  check_gl("binding the evaluator state");

  const auto width = static_cast<std::size_t>(width_);
  std::vector<float> texels, read_back;
  for (std::size_t start = 0; start < points.size(); start += chunk_points()) {
    const std::size_t count = std::min(chunk_points(), points.size() - start);
    const std::size_t rows = (count + width - 1) / width;
    // Whole rows go up and come back; the tail of the last row is padding evaluated at the origin.
    texels.assign(rows * width * 4, 0.0f);
    for (std::size_t i = 0; i < count; ++i) {
      const glm::vec3& p = points[start + i];
      texels[4 * i] = p.x;
      texels[4 * i + 1] = p.y;
      texels[4 * i + 2] = p.z;
    }
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, static_cast<GLsizei>(rows), GL_RGBA, GL_FLOAT, texels.data());
    glViewport(0, 0, width_, static_cast<GLsizei>(rows));
    glDrawArrays(GL_TRIANGLES, 0, 3);
    const auto comps = static_cast<std::size_t>(components_);
    read_back.resize(rows * width * comps);
    // glReadPixels waits for the draw, so no explicit glFinish is needed.
    glReadPixels(0, 0, width_, static_cast<GLsizei>(rows), comps == 4 ? GL_RGBA : GL_RED, GL_FLOAT, read_back.data());
    check_gl("evaluating a chunk of points");
    distances.insert(distances.end(), read_back.begin(), read_back.begin() + static_cast<std::ptrdiff_t>(count * comps));
  }

  glBindTexture(GL_TEXTURE_2D, 0);
  bind_table_texture(0);
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return distances;
}

}  // namespace sdfc::gl
