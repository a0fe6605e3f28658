#pragma once
// What every host of a generated shader in the runtime (the headless evaluator and renderer, the
// viewer) does with GL: check for errors naming the step, build the full-screen program, and set
// uniforms from the compiler's UniformInfo. Plain GL through libepoxy, on the current context; GL
// names are `unsigned` here so that this header needs no GL header.
#include <string>
#include <vector>

#include "glsl/emit.h"

namespace sdfc::gl {

// Discards errors left by earlier, unrelated calls, which would otherwise be blamed on the next step
// checked.
void clear_gl_errors();
// Drains GL's error queue and throws std::runtime_error naming `what` and every error if any was set.
void check_gl(const char* what);
// GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT and the rest, by name.
std::string framebuffer_status_name(unsigned status);

// The full-screen-triangle vertex shader that `sdfc compile --vertex-shader` writes (driver.h),
// linked with `fragment_source`; a "#version 300 es" fragment shader gets the ES one. Throws
// std::runtime_error with the info log (and, with `list_source`, the numbered source) when compiling
// or linking fails.
unsigned link_full_screen_program(const std::string& fragment_source, bool list_source = true);

// Floats per entry of a uniform of this type (1 for "int"); std::invalid_argument for the union
// tables' texture (uploaded with the program) and for a type the runtime cannot set.
int components_of(const UniformInfo& u);
// Sets uniform `u` of `program` at `location` to `values` (components of consecutive entries; an
// array takes up to its size). std::invalid_argument when the count does not fit the type,
// std::runtime_error when GL refuses (a declared type that disagrees with the shader's).
void upload_uniform(unsigned program, int location, const UniformInfo& u, const std::vector<double>& values);

}  // namespace sdfc::gl
