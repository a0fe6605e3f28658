#pragma once
// The CPU reference evaluator: the oracle the generated GLSL is tested against. It mirrors GLSL
// semantics (floor-based mod, GLSL clamp/mix definitions) in float, and runs in double as the
// reference. Built with -ffp-contract=off and without fast-math (see compiler/CMakeLists.txt).
#include <glm/glm.hpp>
#include <vector>

#include "ir/ir.h"

namespace sdfc {

// Distances past everything: the value of an empty instances node.
constexpr double kFarDistance = 1e30;

template <typename T>
class Evaluator {
 public:
  using vec3 = glm::vec<3, T, glm::defaultp>;
  // Params take their defaults; `overrides[i]`, when non-empty, replaces param i's value.
  explicit Evaluator(const Module& m, const std::vector<std::vector<double>>& overrides = {});
  T distance(const vec3& p) const { return shape(module_.root, p); }
  T distance_of(NodeId shape_node, const vec3& p) const { return shape(shape_node, p); }

 private:
  const Module& module_;
  std::vector<std::vector<T>> values_;  // per value node, flattened components
  T shape(NodeId id, const vec3& p) const;
  vec3 v3(NodeId value) const;
  T f1(NodeId value) const { return values_[value][0]; }
};

extern template class Evaluator<float>;
extern template class Evaluator<double>;

}  // namespace sdfc
