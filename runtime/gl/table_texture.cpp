#include "gl/table_texture.h"

#include <stdexcept>
#include <string>

#include <epoxy/gl.h>

namespace sdfc::gl {

const UniformInfo* find_table_texture(const std::vector<UniformInfo>& uniforms) {
  for (const auto& u : uniforms)
    if (u.role == "tables") return &u;
  return nullptr;
}

unsigned create_table_texture(const UniformInfo& tables) {
  const std::size_t row = 4 * kTableTextureWidth;
  if (tables.default_value.empty() || tables.default_value.size() % row != 0)
    throw std::runtime_error("sdfc::gl: internal error: the tables' texture holds " + std::to_string(tables.default_value.size()) +
                             " floats, not whole rows of " + std::to_string(kTableTextureWidth) + " texels");
  const auto height = static_cast<GLsizei>(tables.default_value.size() / row);
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (height > max_size || static_cast<GLint>(kTableTextureWidth) > max_size)
    throw std::runtime_error("sdfc::gl: the union tables' texture (" + std::to_string(kTableTextureWidth) + "x" +
                             std::to_string(height) + ") exceeds this driver's GL_MAX_TEXTURE_SIZE of " +
                             std::to_string(max_size) + " (compile with --table-data const or --no-tables)");
  std::vector<float> texels(tables.default_value.begin(), tables.default_value.end());
  while (glGetError() != GL_NO_ERROR) {
  }
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glActiveTexture(GL_TEXTURE0 + kTableTextureUnit);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  // Unpack state another user of the context may have changed would shift the rows.
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
  glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, static_cast<GLsizei>(kTableTextureWidth), height, 0, GL_RGBA, GL_FLOAT,
               texels.data());
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0);
  if (GLenum e = glGetError(); e != GL_NO_ERROR) {
    glDeleteTextures(1, &texture);
    throw std::runtime_error("sdfc::gl: creating the union tables' texture failed with GL error " + std::to_string(e));
  }
  return texture;
}

unsigned create_program_table_texture(unsigned program, const std::vector<UniformInfo>& uniforms) {
  const UniformInfo* tables = find_table_texture(uniforms);
  if (!tables) return 0;
  const unsigned texture = create_table_texture(*tables);
  use_table_texture_unit(program);
  return texture;
}

void use_table_texture_unit(unsigned program) {
  const GLint location = glGetUniformLocation(program, kTableTextureUniform);
  if (location >= 0) glProgramUniform1i(program, location, kTableTextureUnit);
}

void bind_table_texture(unsigned texture) {
  glActiveTexture(GL_TEXTURE0 + kTableTextureUnit);
  glBindTexture(GL_TEXTURE_2D, texture);
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace sdfc::gl
