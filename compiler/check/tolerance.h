#pragma once
// The tolerance policy for comparing a float evaluation (the shader, or the float interpreter) with
// the double-precision reference. Derivation in spec/tolerance.md.
#include <glm/glm.hpp>

#include "ir/ir.h"

namespace sdfc {

struct TolerancePolicy {
  double scene_scale = 0;        // S: the largest magnitude among the constants and param values, each times the scale factors above it
  std::size_t path_length = 0;   // L: shape nodes on the longest root-to-leaf path
  std::size_t uniform_rotations = 0;  // rotations computed in the shader from uniforms (sin/cos)
  double ulps_per_unit = 0;      // (32 + 8 L): the budget in float ulps of the magnitude M

  // budget(p) = (32 + 8 L) * 2^-23 * M + R * 2^-11 * M, with M = 1 + S + max(|p.x|, |p.y|, |p.z|)
  // and R the uniform rotations (GLSL leaves sin/cos precision undefined; Vulkan's 2^-11 is used).
  double budget(const glm::dvec3& p) const;
  // Magnitudes of the reference past which the comparison is relative: 1e30 "nothing here" values
  // compare equal when both sides are at least this large.
  static constexpr double kFar = 1e29;
};

TolerancePolicy tolerance_policy(const Module& m);

}  // namespace sdfc
