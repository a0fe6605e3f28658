#pragma once
// Renders a complete fragment shader from the compiler (the full shader) into an image, offscreen:
// the same shader the viewer draws, for `sdfc render`, the image tests and the benchmarks.
#include <string>
#include <vector>

#include "gl/context.h"
#include "glsl/emit.h"

namespace sdfc::gl {

// Renders a complete fragment shader (compile_scene with full_shader, glsl410; a "#version 300 es"
// shader, such as glsl300es output or Shadertoy code inside its prelude, gets an ES vertex shader
// on contexts of OpenGL 4.3 and later) into an RGBA8 image,
// offscreen: the same shader the viewer draws, for `sdfc render` and the image tests.
class ImageRenderer {
 public:
  // Compiles and links with a full-screen-triangle vertex shader and sets every uniform from its
  // default. Throws std::runtime_error with the info log on failure.
  ImageRenderer(HeadlessContext& ctx, const std::string& fragment_shader, const std::vector<UniformInfo>& uniforms);
  ~ImageRenderer();
  ImageRenderer(const ImageRenderer&) = delete;
  ImageRenderer& operator=(const ImageRenderer&) = delete;

  // As DistanceEvaluator::set_uniform_values.
  bool set_uniform_values(const std::string& name, const std::vector<float>& values);
  // width*height*4 bytes, rows from the top of the image down; sets sdfc_resolution.
  std::vector<unsigned char> render(int width, int height);
  // The same into an RGBA32F target: width*height*4 floats exactly as the shader wrote them (for
  // RenderMode::Geometry), rows from the top down.
  std::vector<float> render_float(int width, int height);
  // The same into `count` RGBA32F targets at once (locations 0 to count - 1; RenderMode::Geometry
  // writes two), one image per target.
  std::vector<std::vector<float>> render_float_targets(int width, int height, int count);
  // Draws into a target of the given format and waits for the GPU (glFinish) without reading the
  // pixels back: what the benchmarks time. The target is kept between calls of the same size.
  void draw_and_finish(int width, int height);

 private:
  HeadlessContext& ctx_;
  std::vector<UniformInfo> uniforms_;
  unsigned program_ = 0, vertex_array_ = 0;
  unsigned table_texture_ = 0;  // the union tables' texture (gl/table_texture.h), when the shader has one
  unsigned timing_texture_ = 0, timing_framebuffer_ = 0;  // draw_and_finish's target, kept between calls
  int timing_width_ = 0, timing_height_ = 0;
  // Draws one frame into `count` fresh textures of `internal_format` and reads each back (rows top-down).
  template <typename Pixel>
  std::vector<std::vector<Pixel>> draw_and_read(int width, int height, unsigned internal_format, unsigned type, int count = 1);
};

}  // namespace sdfc::gl
