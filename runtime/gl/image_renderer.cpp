#include "gl/image_renderer.h"
#include "gl/gl_calls.h"
#include "gl/table_texture.h"
#include "driver.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <stdexcept>

namespace sdfc::gl {

ImageRenderer::ImageRenderer(HeadlessContext& ctx, const std::string& fragment_shader, const std::vector<UniformInfo>& uniforms)
    : ctx_(ctx), uniforms_(uniforms) {
  ctx_.require_current();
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
  ctx_.require_current();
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
std::vector<std::vector<Pixel>> ImageRenderer::draw_and_read(int width, int height, unsigned internal_format, unsigned type,
                                                             int count) {
  check_image_size(width, height);
  if (count < 1 || count > 8) throw std::invalid_argument("sdfc::gl: " + std::to_string(count) + " render targets");
  ctx_.require_current();
  clear_gl_errors();
  set_draw_state();
  const auto n = static_cast<std::size_t>(count);
  std::vector<GLuint> colors(n, 0);
  std::vector<GLenum> buffers(n);
  GLuint fbo = 0;
  glGenTextures(count, colors.data());
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  for (std::size_t i = 0; i < n; ++i) {
    glBindTexture(GL_TEXTURE_2D, colors[i]);
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, GL_RGBA, type, nullptr);
    buffers[i] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i);
    glFramebufferTexture2D(GL_FRAMEBUFFER, buffers[i], GL_TEXTURE_2D, colors[i], 0);
  }
  glDrawBuffers(count, buffers.data());
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  std::vector<std::vector<Pixel>> images;
  if (status == GL_FRAMEBUFFER_COMPLETE) {
    draw_full_screen(program_, vertex_array_, table_texture_, width, height);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<Pixel> rows(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
      glReadBuffer(buffers[i]);
      glReadPixels(0, 0, width, height, GL_RGBA, type, rows.data());
      images.push_back(flip_rows(rows, width, height));
    }
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);  // GL's default, for whoever reads pixels next
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(count, colors.data());
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("sdfc::gl: image framebuffer incomplete: " + framebuffer_status_name(status));
  check_gl("rendering an image");
  return images;
}

std::vector<unsigned char> ImageRenderer::render(int width, int height) {
  return draw_and_read<unsigned char>(width, height, GL_RGBA8, GL_UNSIGNED_BYTE).front();
}

std::vector<float> ImageRenderer::render_float(int width, int height) {
  return draw_and_read<float>(width, height, GL_RGBA32F, GL_FLOAT).front();
}

std::vector<std::vector<float>> ImageRenderer::render_float_targets(int width, int height, int count) {
  return draw_and_read<float>(width, height, GL_RGBA32F, GL_FLOAT, count);
}

void ImageRenderer::draw_and_finish(int width, int height) {
  check_image_size(width, height);
  ctx_.require_current();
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
