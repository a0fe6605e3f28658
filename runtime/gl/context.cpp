#include "gl/context.h"

// libepoxy resolves both EGL and GL entry points at run time, so the library links against no
// particular GL vendor and a missing driver shows up as an error from create(), not a load failure.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace sdfc::gl {

namespace {

std::string egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "EGL error 0x%04X", static_cast<unsigned>(code));
      return buf;
    }
  }
}

std::string last_egl_error() { return egl_error_name(eglGetError()); }

// Extension strings are space-separated names; a plain strstr would let "EGL_KHR_context" match
// inside "EGL_KHR_context_flush_control".
bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t len = std::strlen(name);
  for (const char* at = list; (at = std::strstr(at, name)) != nullptr; at += len) {
    const bool starts = at == list || at[-1] == ' ';
    const bool ends = at[len] == ' ' || at[len] == '\0';
    if (starts && ends) return true;
  }
  return false;
}

// eglGetPlatformDisplayEXT hands every caller the same display, and eglTerminate tears it down for
// all of them, so the display is terminated only when the last context that initialised it goes.
std::mutex display_mutex;
int display_users = 0;

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

std::unique_ptr<HeadlessContext> HeadlessContext::create(std::string* error) {
  std::string ignored;
  std::string& why = error ? *error : ignored;
  why.clear();
  if (!epoxy_has_egl()) {
    why = "libEGL could not be loaded (is libegl1 with a vendor library such as libegl-mesa0 installed?)";
    return nullptr;
  }
  // Client extensions are queried on EGL_NO_DISPLAY; without EGL_EXT_client_extensions this is NULL.
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_base") || !has_extension(client, "EGL_MESA_platform_surfaceless")) {
    // glvnd with no vendor library answers with an empty list rather than an error.
    why = std::string("EGL lacks EGL_EXT_platform_base or EGL_MESA_platform_surfaceless (client extensions: ") +
          (client && *client ? client : "none; is an EGL vendor library such as libegl-mesa0 installed?") + ")";
    return nullptr;
  }

  std::unique_ptr<HeadlessContext> ctx(new HeadlessContext());
  EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) {
    why = "eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA) failed: " + last_egl_error();
    return nullptr;
  }
  {
    std::lock_guard<std::mutex> lock(display_mutex);
    EGLint egl_major = 0, egl_minor = 0;
    if (!eglInitialize(display, &egl_major, &egl_minor)) {
      why = "eglInitialize on the surfaceless display failed: " + last_egl_error() +
            " (no usable driver; EGL_LOG_LEVEL=debug makes Mesa say why)";
      return nullptr;
    }
    ++display_users;
  }
  ctx->display_ = display;
  ctx->holds_display_ = true;

  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  const std::string on = std::string(" (EGL vendor ") + (vendor ? vendor : "unknown") + ")";
  if (!has_extension(extensions, "EGL_KHR_no_config_context") &&
      !has_extension(extensions, "EGL_MESA_configless_context")) {
    why = "EGL lacks EGL_KHR_no_config_context" + on;
    return nullptr;
  }
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
    why = "EGL lacks EGL_KHR_surfaceless_context" + on;
    return nullptr;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why = "eglBindAPI(EGL_OPENGL_API) failed: " + last_egl_error() + on;
    return nullptr;
  }

  // 4.5 first (what real drivers offer); 4.1 is the least the glsl410 snippets need.
  const EGLint versions[][2] = {{4, 5}, {4, 1}};
  EGLContext context = EGL_NO_CONTEXT;
  std::string attempts;
  for (const auto& v : versions) {
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, v[0], EGL_CONTEXT_MINOR_VERSION, v[1],
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context != EGL_NO_CONTEXT) break;
    attempts += " " + std::to_string(v[0]) + "." + std::to_string(v[1]) + ": " + last_egl_error() + ";";
  }
  if (context == EGL_NO_CONTEXT) {
    why = "eglCreateContext could not make an OpenGL 4.5 or 4.1 core context:" + attempts + on;
    return nullptr;
  }
  ctx->context_ = context;
  if (!ctx->make_current()) {
    why = "eglMakeCurrent with EGL_NO_SURFACE failed: " + last_egl_error() + on;
    return nullptr;
  }

  glGetIntegerv(GL_MAJOR_VERSION, &ctx->major_);
  glGetIntegerv(GL_MINOR_VERSION, &ctx->minor_);
  ctx->renderer_ = gl_string(GL_RENDERER);
  ctx->version_ = gl_string(GL_VERSION);
  if (ctx->major_ < 4 || (ctx->major_ == 4 && ctx->minor_ < 1)) {
    why = "the context is OpenGL " + ctx->version_ + " on " + ctx->renderer_ + "; 4.1 or later is needed";
    return nullptr;
  }
  return ctx;
}

HeadlessContext::~HeadlessContext() {
  auto display = static_cast<EGLDisplay>(display_);
  auto context = static_cast<EGLContext>(context_);
  if (context != EGL_NO_CONTEXT) {
    // Only unbind when it is ours: another context may be current on this thread by now.
    if (eglGetCurrentContext() == context) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
  }
  if (holds_display_) {
    std::lock_guard<std::mutex> lock(display_mutex);
    if (--display_users == 0) eglTerminate(display);
  }
}

bool HeadlessContext::make_current() const {
  auto context = static_cast<EGLContext>(context_);
  if (eglGetCurrentContext() == context) return true;
  return eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE;
}

void HeadlessContext::require_current() const {
  if (!make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
}

}  // namespace sdfc::gl
