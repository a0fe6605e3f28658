#pragma once
// An EGL surfaceless OpenGL core context: what the headless evaluator and renderer draw in, on a
// GPU or on Mesa's llvmpipe in CI. No window system is involved.
#include <memory>
#include <string>

namespace sdfc::gl {

// Current on the calling thread while it lives. Creating a second context makes that one current
// instead; the evaluator and the renderer re-make their own context current before touching GL, so
// several contexts on one thread still work.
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
  // Mesa's software rasterizer, whose limits (spec/tolerance.md, "Renderer limits") differ from a GPU's.
  bool is_llvmpipe() const { return renderer_.find("llvmpipe") != std::string::npos; }
  // Makes this context current on the calling thread; false when EGL refuses.
  bool make_current() const;
  // The same, throwing std::runtime_error with EGL's error when it refuses.
  void require_current() const;

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;  // EGLDisplay and EGLContext, kept opaque so this header needs no EGL
  void* context_ = nullptr;
  int major_ = 0, minor_ = 0;
  std::string renderer_, version_;  // read once at creation: later the context may not be current
  bool holds_display_ = false;      // counted in the process-wide users of the shared EGL display
};

}  // namespace sdfc::gl
