#pragma once
// The compiled scene on the GPU: its full fragment shader over one full-screen triangle, with the
// uniforms fed from the panel and the camera each frame.
#include <memory>
#include <string>
#include <vector>

#include "viewer/camera.h"
#include "viewer/scene_state.h"

namespace sdfc::viewer {

class ScreenProgram {
 public:
  // Needs a current OpenGL 4.1 core context. nullptr with the driver's info log in *error when it
  // rejects the shader (or the union tables' texture). Vec3 arrays and their counts get their
  // defaults here, once, and the tables' texture is uploaded.
  static std::unique_ptr<ScreenProgram> build(const CompiledScene& scene, std::string* error);
  ~ScreenProgram();
  ScreenProgram(const ScreenProgram&) = delete;
  ScreenProgram& operator=(const ScreenProgram&) = delete;

  // Draws into the bound framebuffer, `width` x `height` pixels, with the state's slider values.
  void draw(const SceneState& state, const OrbitCamera& camera, int width, int height) const;

  // Sets a uniform of the compiled scene (gl::upload_uniform's checks), e.g. the physics bodies'
  // (physics/shader_state.h); nothing for one the driver optimised out.
  void set_uniform_values(const std::string& name, const std::vector<float>& values) const;
  const std::vector<UniformInfo>& uniforms() const { return uniforms_; }

  double link_ms = 0;  // GL compile and link time

 private:
  ScreenProgram() = default;
  enum class Feed { Param, Resolution, CameraPosition, CameraTarget, CameraFov };
  struct Slot {
    Feed feed;
    std::string param;
    int components;
    int location;
  };
  unsigned program_ = 0, vertex_array_ = 0;
  unsigned table_texture_ = 0;  // the union tables' texture (gl/table_texture.h), when the shader has one
  std::vector<UniformInfo> uniforms_;
  std::vector<Slot> slots_;  // the uniforms set every frame
};

}  // namespace sdfc::viewer
