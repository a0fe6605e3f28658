#include "gl/headless_gl.h"
#include "gl/table_texture.h"
#include "driver.h"

// libepoxy resolves both EGL and GL entry points at run time, so the library links against no
// particular GL vendor and a missing driver shows up as an error from create(), not a load failure.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace sdfc::gl {

namespace {

// ---- EGL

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

// ---- GL

std::string gl_error_name(GLenum code) {
  switch (code) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_CONTEXT_LOST: return "GL_CONTEXT_LOST";
    default: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "GL error 0x%04X", code);
      return buf;
    }
  }
}

// Errors left by earlier, unrelated calls would otherwise be blamed on the next step checked. The
// bound matters on a lost context, where glGetError need not ever return GL_NO_ERROR.
void clear_gl_errors() {
  for (int i = 0; i < 64 && glGetError() != GL_NO_ERROR; ++i) {
  }
}

// Drains the error queue (several flags can be pending) and throws if any was set, naming the step,
// so a failure points at the call that caused it rather than at the next check.
void check_gl(const char* what) {
  std::string errors;
  GLenum e = glGetError();
  for (int i = 0; i < 64 && e != GL_NO_ERROR; ++i, e = glGetError()) {
    if (!errors.empty()) errors += ", ";
    errors += gl_error_name(e);
  }
  if (!errors.empty()) throw std::runtime_error(std::string("sdfc::gl: ") + what + " failed: " + errors);
}

std::string framebuffer_status_name(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
    case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS: return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
    default: return gl_error_name(status);
  }
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

std::string numbered(const std::string& source) {
  std::ostringstream out;
  std::istringstream in(source);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    char num[16];
    std::snprintf(num, sizeof num, "%4d  ", n);
    out << num << line << '\n';
  }
  return out.str();
}

GLuint compile_shader(GLenum stage, const std::string& source) {
  GLuint shader = glCreateShader(stage);
  if (shader == 0) throw std::runtime_error("sdfc::gl: glCreateShader failed: " + gl_error_name(glGetError()));
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE, log_length = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &log_length);
  std::string log(static_cast<std::size_t>(std::max(log_length, 1)), '\0');
  glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
  log.resize(std::strlen(log.c_str()));
  glDeleteShader(shader);
  // Drivers number lines from the #version line, so the listing is numbered the same way.
  throw std::runtime_error(std::string("sdfc::gl: ") + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                           " shader failed to compile:\n" + log + "\nsource:\n" + numbered(source));
}

// Fragment shader names avoid the compiler's namespaces ("u_" + param name, "sdfc_" helpers and uniforms, and
// short temporaries), so no scene can declare something that collides with them.
// The full-screen-triangle vertex shader linked with `fragment_source`: the one `sdfc compile
// --vertex-shader` writes for engines (driver.h), so every GL test draws with the shipped one. A
// GLSL ES 3.00 fragment shader (glsl300es and Shadertoy output) gets the ES one: a program cannot
// mix ES and desktop shaders, and an OpenGL 4.3+ context compiles ES 3.00 (ARB_ES3_compatibility).
// Throws with the info log and the numbered fragment source when compiling or linking fails.
GLuint link_full_screen_program(const std::string& fragment_source) {
  const bool es = fragment_source.rfind("#version 300 es", 0) == 0;
  GLuint vs = compile_shader(GL_VERTEX_SHADER, fullscreen_vertex_shader(es ? Target::Glsl300es : Target::Glsl410));
  GLuint fs = 0;
  try {
    fs = compile_shader(GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  // Flagged for deletion now; they go when the program does.
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    GLint log_length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &log_length);
    std::string log(static_cast<std::size_t>(std::max(log_length, 1)), '\0');
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    glDeleteProgram(program);
    throw std::runtime_error("sdfc::gl: program failed to link:\n" + log + "\nfragment source:\n" + numbered(fragment_source));
  }
  return program;
}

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

int components_of(const UniformInfo& u) {
  if (u.role == "tables")
    throw std::invalid_argument("sdfc::gl: " + u.name + " is the union tables' texture: the renderer uploads it with the program");
  if (u.type == "float" || u.type == "int") return 1;
  if (u.type == "vec2") return 2;
  if (u.type == "vec3") return 3;
  if (u.type == "vec4") return 4;  // Shadertoy's iMouse, in the tests
  throw std::invalid_argument("sdfc::gl: uniform " + u.name + " has unsupported type '" + u.type + "'");
}

// Uploads `values` (components of consecutive entries) to uniform `u` at `location`. The values
// arrive as doubles from UniformInfo so that defaults and overrides share one path.
void upload_uniform(GLuint program, GLint location, const UniformInfo& u, const std::vector<double>& values) {
  const int comps = components_of(u);
  const std::size_t entries = values.size() / static_cast<std::size_t>(comps);
  if (values.size() % static_cast<std::size_t>(comps) != 0 || (u.array_size == 0 && entries != 1) ||
      (u.array_size != 0 && entries > u.array_size))
    throw std::invalid_argument("sdfc::gl: uniform " + u.name + " (" + u.type +
                                (u.array_size ? "[" + std::to_string(u.array_size) + "]" : "") + ") cannot take " +
                                std::to_string(values.size()) + " values");
  if (entries == 0) return;
  const auto count = static_cast<GLsizei>(entries);
  // glProgramUniform (GL 4.1) sets the program's state without binding it, so uploads do not
  // depend on, or disturb, which program is in use.
  if (u.type == "int") {
    std::vector<GLint> ints;
    for (double v : values) ints.push_back(static_cast<GLint>(std::lround(v)));
    glProgramUniform1iv(program, location, count, ints.data());
  } else {
    std::vector<GLfloat> floats;
    for (double v : values) floats.push_back(static_cast<GLfloat>(v));
    if (comps == 1) glProgramUniform1fv(program, location, count, floats.data());
    if (comps == 2) glProgramUniform2fv(program, location, count, floats.data());
    if (comps == 3) glProgramUniform3fv(program, location, count, floats.data());
    if (comps == 4) glProgramUniform4fv(program, location, count, floats.data());
  }
  // A declared type that disagrees with the shader's shows up here as GL_INVALID_OPERATION.
  check_gl(("setting uniform " + u.name + " (" + u.type + ")").c_str());
}

}  // namespace

// ---- HeadlessContext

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

// ---- DistanceEvaluator

DistanceEvaluator::DistanceEvaluator(HeadlessContext& ctx, const std::string& snippet,
                                     const std::vector<UniformInfo>& uniforms, FieldOutput output)
    : ctx_(ctx), uniforms_(uniforms), components_(output == FieldOutput::Colour ? 4 : 1) {
  if (!ctx_.make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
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
  if (!ctx_.make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
  const GLint location = glGetUniformLocation(program_, name.c_str());
  components_of(*it);  // an unsupported type is an error even when the uniform is inactive
  if (location < 0) return false;
  upload_uniform(program_, location, *it, std::vector<double>(values.begin(), values.end()));
  return true;
}

std::vector<float> DistanceEvaluator::evaluate(const std::vector<glm::vec3>& points) {
  std::vector<float> distances;
  if (points.empty()) return distances;
  if (!ctx_.make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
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

// ---- ImageRenderer

ImageRenderer::ImageRenderer(HeadlessContext& ctx, const std::string& fragment_shader, const std::vector<UniformInfo>& uniforms)
    : ctx_(ctx), uniforms_(uniforms) {
  if (!ctx_.make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
  clear_gl_errors();
  program_ = link_full_screen_program(fragment_shader);
  try {
    glGenVertexArrays(1, &vertex_array_);
    for (const auto& u : uniforms_) {
      if (u.role == "tables") continue;  // a texture, below
      GLint location = glGetUniformLocation(program_, u.name.c_str());
      if (location >= 0 && !u.default_value.empty()) upload_uniform(program_, location, u, u.default_value);
    }
    table_texture_ = create_program_table_texture(program_, uniforms_);
    check_gl("creating the image renderer");
  } catch (...) {
    // The destructor does not run for a constructor that throws.
    if (table_texture_) glDeleteTextures(1, &table_texture_);
    if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
    glDeleteProgram(program_);
    throw;
  }
}

ImageRenderer::~ImageRenderer() {
  if (!ctx_.make_current()) return;
  if (timing_framebuffer_) glDeleteFramebuffers(1, &timing_framebuffer_);
  if (timing_texture_) glDeleteTextures(1, &timing_texture_);
  if (table_texture_) glDeleteTextures(1, &table_texture_);
  if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
  if (program_) glDeleteProgram(program_);
}

bool ImageRenderer::set_uniform_values(const std::string& name, const std::vector<float>& values) {
  auto it = std::find_if(uniforms_.begin(), uniforms_.end(), [&](const UniformInfo& u) { return u.name == name; });
  if (it == uniforms_.end()) throw std::invalid_argument("sdfc::gl: no uniform named " + name);
  if (!ctx_.make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
  components_of(*it);  // the tables' texture, or an unsupported type, is an error even when inactive
  const GLint location = glGetUniformLocation(program_, name.c_str());
  if (location < 0) return false;
  upload_uniform(program_, location, *it, std::vector<double>(values.begin(), values.end()));
  return true;
}

namespace {

void check_image_size(int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw std::invalid_argument("sdfc::gl: image size " + std::to_string(width) + "x" + std::to_string(height) + " is out of range");
}

void set_draw_state() {
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_FRAMEBUFFER_SRGB);
}

// One full-screen triangle into the bound framebuffer, with sdfc_resolution set to its size and the
// tables' texture (0: none) bound.
void draw_full_screen(GLuint program, GLuint vertex_array, GLuint table_texture, int width, int height) {
  GLint location = glGetUniformLocation(program, kResolutionUniform);
  if (location >= 0) glProgramUniform2f(program, location, static_cast<float>(width), static_cast<float>(height));
  glViewport(0, 0, width, height);
  glUseProgram(program);
  glBindVertexArray(vertex_array);
  bind_table_texture(table_texture);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  bind_table_texture(0);
}

// GL's rows run bottom-up; images run top-down.
template <typename Pixel>
std::vector<Pixel> flip_rows(const std::vector<Pixel>& rows, int width, int height) {
  std::vector<Pixel> image(rows.size());
  const std::size_t stride = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(height - 1 - y) * stride), stride,
                image.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * stride));
  return image;
}

}  // namespace

template <typename Pixel>
std::vector<Pixel> ImageRenderer::draw_and_read(int width, int height, unsigned internal_format, unsigned type) {
  check_image_size(width, height);
  if (!ctx_.make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
  clear_gl_errors();
  set_draw_state();
  GLuint color = 0, fbo = 0;
  glGenTextures(1, &color);
  glBindTexture(GL_TEXTURE_2D, color);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, GL_RGBA, type, nullptr);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  std::vector<Pixel> rows(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (status == GL_FRAMEBUFFER_COMPLETE) {
    draw_full_screen(program_, vertex_array_, table_texture_, width, height);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, type, rows.data());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);  // GL's default, for whoever reads pixels next
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &color);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("sdfc::gl: image framebuffer incomplete: " + framebuffer_status_name(status));
  check_gl("rendering an image");
  return flip_rows(rows, width, height);
}

std::vector<unsigned char> ImageRenderer::render(int width, int height) {
  return draw_and_read<unsigned char>(width, height, GL_RGBA8, GL_UNSIGNED_BYTE);
}

std::vector<float> ImageRenderer::render_float(int width, int height) {
  return draw_and_read<float>(width, height, GL_RGBA32F, GL_FLOAT);
}

void ImageRenderer::draw_and_finish(int width, int height) {
  check_image_size(width, height);
  if (!ctx_.make_current()) throw std::runtime_error("sdfc::gl: eglMakeCurrent failed: " + last_egl_error());
  clear_gl_errors();
  set_draw_state();
  if (timing_framebuffer_ == 0 || timing_width_ != width || timing_height_ != height) {
    if (timing_framebuffer_) glDeleteFramebuffers(1, &timing_framebuffer_);
    if (timing_texture_) glDeleteTextures(1, &timing_texture_);
    glGenTextures(1, &timing_texture_);
    glBindTexture(GL_TEXTURE_2D, timing_texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glGenFramebuffers(1, &timing_framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, timing_framebuffer_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, timing_texture_, 0);
    timing_width_ = width;
    timing_height_ = height;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, timing_framebuffer_);
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    throw std::runtime_error("sdfc::gl: timing framebuffer incomplete: " + framebuffer_status_name(status));
  }
  draw_full_screen(program_, vertex_array_, table_texture_, width, height);
  glFinish();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl("drawing a timed frame");
}

}  // namespace sdfc::gl
