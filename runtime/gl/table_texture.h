#pragma once
// The union tables' texture (spec/nodes.md, "Union tables"): how whoever draws a generated shader
// (the headless evaluator and renderer, the viewer) creates and binds the `sdfc_tables` sampler
// that a shader with TableData::Texture reads. Plain GL through libepoxy, on the current context.
#include <vector>

#include "glsl/emit.h"

namespace sdfc::gl {

// The unit the tables' sampler reads from: unit 0 stays free for a host's own texture (the
// evaluator's points).
inline constexpr int kTableTextureUnit = 1;

// The tables' entry of a uniform list (role "tables"), or null when the shader has no tables' texture.
const UniformInfo* find_table_texture(const std::vector<UniformInfo>& uniforms);

// An RGBA32F texture of kTableTextureWidth-texel rows holding the entry's texels, nearest filtering
// and one level (complete without mipmaps; texelFetch reads it exactly). Returns the GL name (the
// caller deletes it); throws std::runtime_error when GL refuses (a texture beyond GL_MAX_TEXTURE_SIZE).
unsigned create_table_texture(const UniformInfo& tables);

// What every host of a generated shader does with a uniform list: creates the tables' texture when
// the list has one (0 when not) and points the program's sampler at kTableTextureUnit. Throws as
// create_table_texture does.
unsigned create_program_table_texture(unsigned program, const std::vector<UniformInfo>& uniforms);

// Points the program's sdfc_tables sampler at kTableTextureUnit (nothing when the driver dropped it).
void use_table_texture_unit(unsigned program);

// Binds `texture` (0: none) to kTableTextureUnit and leaves unit 0 active.
void bind_table_texture(unsigned texture);

}  // namespace sdfc::gl
