#pragma once
// Headless OpenGL: runs the compiler's emitted `float sceneSDF(vec3 p)` on the GPU (or Mesa llvmpipe
// in CI) and reads the distances back, so tests can hold the generated GLSL against the CPU
// evaluator. No window system is involved: an EGL surfaceless display, a config-less core context,
// and an offscreen framebuffer.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "glsl/emit.h"

namespace sdfc::gl {

// An EGL surfaceless OpenGL core context, current on the calling thread while it lives.
// Creating a second context makes that one current instead; DistanceEvaluator re-makes its own
// context current before touching GL, so several contexts on one thread still work.
class HeadlessContext {
 public:
  // nullptr and a reason in *error when no context can be made (no EGL, no driver).
  static std::unique_ptr<HeadlessContext> create(std::string* error);
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  std::string renderer() const { return renderer_; }  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const { return version_; }    // GL_VERSION
  int major_version() const { return major_; }  // GL_MAJOR_VERSION of the context made
  int minor_version() const { return minor_; }  // GL_MINOR_VERSION
  // Makes this context current on the calling thread; false when EGL refuses.
  bool make_current() const;

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;  // EGLDisplay and EGLContext, kept opaque so this header needs no EGL
  void* context_ = nullptr;
  int major_ = 0, minor_ = 0;
  std::string renderer_, version_;  // read once at creation: later the context may not be current
  bool holds_display_ = false;      // counted in the process-wide users of the shared EGL display
};

// What a DistanceEvaluator's program computes at each point: sceneSDF, or (for a scene with colour)
// sceneColor.
enum class FieldOutput { Distance, Colour };

// Runs the emitted glsl410 snippet (text exactly as the compiler emits it: no #version line; it
// declares its own uniforms, possibly with initializers) on points. Must not outlive its context.
class DistanceEvaluator {
 public:
  // Prepends "#version 410 core", appends a fragment shader main. Throws std::runtime_error with the
  // GL info log (and the numbered source) on compile/link failure. Sets every uniform from its
  // UniformInfo default (arrays: the active entries; uniforms the GL compiler optimised out are
  // skipped).
  DistanceEvaluator(HeadlessContext& ctx, const std::string& snippet, const std::vector<UniformInfo>& uniforms,
                    FieldOutput output = FieldOutput::Distance);
  ~DistanceEvaluator();
  DistanceEvaluator(const DistanceEvaluator&) = delete;
  DistanceEvaluator& operator=(const DistanceEvaluator&) = delete;

  // Replaces a uniform's value: one value per component ("vec3": 3 per entry; arrays: as many
  // entries as given, from entry 0; "int": the values are rounded). Returns false when the uniform
  // is declared but the GL compiler optimised it out; throws std::invalid_argument for a name not
  // in the uniform list, a value count that does not fit its type, or the union tables' texture
  // (its texels are the scene's constants, uploaded once with the program).
  bool set_uniform_values(const std::string& name, const std::vector<float>& values);

  // One distance per point, in order, exactly as the shader wrote them (NaN and Inf included).
  // Throws std::runtime_error on a GL error or an incomplete framebuffer.
  // (FieldOutput::Colour: four floats per point, the colour and a 0.)
  std::vector<float> evaluate(const std::vector<glm::vec3>& points);
  // FieldOutput::Colour: sceneColor at each point.
  std::vector<glm::vec3> evaluate_colours(const std::vector<glm::vec3>& points);

  // How many points one draw covers; larger batches are split into draws of this size.
  std::size_t chunk_points() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }

 private:
  HeadlessContext& ctx_;
  std::vector<UniformInfo> uniforms_;
  unsigned program_ = 0, vertex_array_ = 0, points_texture_ = 0, distance_texture_ = 0, framebuffer_ = 0;
  unsigned table_texture_ = 0;  // the union tables' texture (gl/table_texture.h), when the shader has one
  int width_ = 0, height_ = 0;  // the chunk: points texture and render target size
  int components_ = 1;          // floats per point written: 1 (R32F distance) or 4 (RGBA32F colour)
  void release() noexcept;
};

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
  // Draws one frame into a fresh texture of `internal_format` and reads it back (rows bottom-up).
  template <typename Pixel>
  std::vector<Pixel> draw_and_read(int width, int height, unsigned internal_format, unsigned type);
};

}  // namespace sdfc::gl
