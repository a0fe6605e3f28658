#include "gl/gl_calls.h"
#include "driver.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace sdfc::gl {

namespace {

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

GLuint compile_shader(GLenum stage, const std::string& source, bool list_source) {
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
                           " shader failed to compile:\n" + log + (list_source ? "\nsource:\n" + numbered(source) : std::string()));
}

}  // namespace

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

// The full-screen-triangle vertex shader linked with `fragment_source`: the one `sdfc compile
// --vertex-shader` writes for engines (driver.h), so every GL test draws with the shipped one. A
// GLSL ES 3.00 fragment shader (glsl300es and Shadertoy output) gets the ES one: a program cannot
// mix ES and desktop shaders, and an OpenGL 4.3+ context compiles ES 3.00 (ARB_ES3_compatibility).
// Throws with the info log (and, with list_source, the numbered source) when compiling or linking fails.
GLuint link_full_screen_program(const std::string& fragment_source, bool list_source) {
  const bool es = fragment_source.rfind("#version 300 es", 0) == 0;
  GLuint vs = compile_shader(GL_VERTEX_SHADER, fullscreen_vertex_shader(es ? Target::Glsl300es : Target::Glsl410), true);
  GLuint fs = 0;
  try {
    fs = compile_shader(GL_FRAGMENT_SHADER, fragment_source, list_source);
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
    throw std::runtime_error("sdfc::gl: program failed to link:\n" + log +
                             (list_source ? "\nfragment source:\n" + numbered(fragment_source) : std::string()));
  }
  return program;
}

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

}  // namespace sdfc::gl
