#pragma once
// The world's state as the scene's shaders and its CPU twin read it after a step: the one place
// `sdfc render`, the viewer and the benches get the bodies' uniform values from. No GL here: the
// caller sets each value its own way (gl::ImageRenderer, the viewer's ScreenProgram).
#include <cstddef>
#include <string>
#include <vector>

#include "glsl/emit.h"
#include "physics/world.h"

namespace sdfc::physics {

struct UniformValues {
  std::string name;  // the GLSL uniform
  std::vector<float> values;
};

// The uniforms among `uniforms` (a full shader's, CompileOutput::uniforms) that carry the bodies:
// the balls' centres (the whole array, zeros past the active ones), their active count and, where
// the shader culls them, their group boxes (driver.h, instance_groups_for); each bound body's vec3
// param. Only uniforms the shader declares: a param no geometry reads has none.
std::vector<UniformValues> shader_uniforms(const World& world, const std::vector<UniformInfo>& uniforms);

// The same state for the CPU evaluator: one entry per param (`param_count` of them), the bodies'
// centres in those they drive, empty (the param's default) in the others.
std::vector<std::vector<double>> param_overrides(const World& world, std::size_t param_count);

}  // namespace sdfc::physics
