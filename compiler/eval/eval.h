#pragma once
// The CPU reference evaluator: the oracle the generated GLSL is tested against. It mirrors GLSL
// semantics (floor-based mod, GLSL min/max/clamp definitions) in float, runs in double as the
// reference, and on Dual<double> for exact gradients. Built with -ffp-contract=off and without
// fast-math (see compiler/CMakeLists.txt).
//
// Evaluation is batched: one walk over the IR per batch of points, each node looping over the whole
// batch, so the per-node dispatch cost is paid once per batch rather than once per point. Shared
// nodes (more than one user) reached again with the same points are computed once per batch.
#include <cstdint>
#include <glm/glm.hpp>
#include <map>
#include <vector>

#include "catalogue/catalogue.h"
#include "math/dual.h"
#include "math/vec.h"
#include "ir/ir.h"
#include "passes/culling.h"
#include "support/task.h"

namespace sdfc {

// Distances past everything: the value of an empty instances node.
constexpr double kFarDistance = 1e30;

template <typename T>
class Evaluator {
 public:
  using S = typename ScalarOf<T>::type;  // the type values (params, constants) are computed in
  using vec3 = cpu::V3<T>;
  static constexpr std::size_t kBatch = 256;

  // Params take their defaults; `overrides[i]`, when non-empty, replaces param i's value. With
  // `cull`, large unions skip far children exactly as the generated code does (passes/culling.h).
  explicit Evaluator(const Module& m, const std::vector<std::vector<double>>& overrides = {}, bool cull = true);
  // Culled by a plan made beforehand: the pipeline's culling stage (CompileOutput::culling, union
  // tables included), so that the evaluator walks exactly the groups and boxes the shader walks.
  // `plan` must be m's (of the module sceneSDF was written from); a plan of another is an
  // internal error.
  Evaluator(const Module& m, const CullPlan& plan, const std::vector<std::vector<double>>& overrides = {});

  T distance(const vec3& p) const;
  // The same at a double-precision point, rounded to the evaluator's precision first.
  T distance_at(const glm::dvec3& p) const {
    return distance(vec3(T(static_cast<S>(p.x)), T(static_cast<S>(p.y)), T(static_cast<S>(p.z))));
  }
  // Distances of n points into out[0..n), in batches of kBatch.
  void distances(const vec3* points, std::size_t n, T* out) const;
  // The same, split over `threads` threads (0: one per hardware thread).
  void distances_parallel(const vec3* points, std::size_t n, T* out, unsigned threads = 0) const;

 private:
  struct Points {
    int id;
    std::vector<vec3> p;
  };
  struct Run {
    int next_id = 1;
    std::map<std::pair<NodeId, int>, std::vector<T>> memo;
  };

  const Module& module_;
  std::vector<std::vector<S>> values_;  // per value node, flattened components
  std::vector<std::uint32_t> users_;    // per shape node: how many shape nodes use it
  CullPlan cull_;                       // empty without culling
  std::map<NodeId, std::vector<float>> instance_groups_;  // culled instances: their group boxes

  // The walk is coroutines (support/task.h), one per node reached, so that a graph 1,000 levels deep
  // does not recurse on the native stack: a kind's code reaches a child with co_await shape(...).
  Task<> culled_instances(Run& run, const Node& n, const InstancesCulling& plan, const std::vector<float>& groups,
                          const Points& pts, T* out) const;

  Task<> culled_union(Run& run, const Node& n, const UnionCulling& plan, const Points& pts, T* out) const;

  Task<> instances(Run& run, NodeId id, const Node& n, const Points& pts, T* out) const;
  Args<T> args_of(const Node& n) const;  // the node's args by name, for its kind's hooks

  Task<> shape(Run& run, NodeId id, const Points& pts, T* out) const;
  Task<> shared(Run& run, NodeId id, const Points& pts, T* out) const;
  Task<> compute(Run& run, NodeId id, const Points& pts, T* out) const;
  Points derive(Run& run, std::size_t n) const { return Points{run.next_id++, std::vector<vec3>(n)}; }
  cpu::V3<S> v3(NodeId value) const {
    const auto& v = values_[value];
    return {v[0], v[1], v[2]};
  }
  S f1(NodeId value) const { return values_[value][0]; }
  // An instances node's colours, one per position (empty without colours).
  std::vector<S> instance_colours(const Node& n) const;
};

extern template class Evaluator<float>;
extern template class Evaluator<double>;
extern template class Evaluator<Dual<double>>;
extern template class Evaluator<Dual<float>>;
extern template class Evaluator<Coloured<float>>;
extern template class Evaluator<Coloured<double>>;

// The colour of the surface nearest each point (the field's value decides it, as it decides the
// distance: spec/nodes.md, "Colour"), with what the differential check holds other evaluators to
// (eval/colour.h): the margin, in distance units, within which every decision behind the colour
// is safe, and the slack the blends' weights add. Evaluate with an Evaluator<Coloured<S>> made
// without culling, as the colour function is written.
struct ColourSample {
  glm::dvec3 colour{0.0};
  double distance = 0, margin = 0, slack = 0;
};
template <typename S>
std::vector<ColourSample> colours_at(const Evaluator<Coloured<S>>& e, const std::vector<glm::dvec3>& points, unsigned threads = 0);

// Every value node's components in double, with params at their defaults (empty for shape nodes):
// what the shader computes before it looks at p.
std::vector<std::vector<double>> value_defaults(const Module& m);

// The distance and its gradient at p, exact (dual numbers) in double. The gradient is zero where the
// field has none (a sphere's centre); callers normalize with a fallback.
struct DistanceGradient {
  double distance;
  glm::dvec3 gradient;
};
DistanceGradient gradient_at(const Evaluator<Dual<double>>& e, const glm::dvec3& p);
// Central differences with step h, in double: the cross-check for the dual-number gradient.
glm::dvec3 finite_difference_gradient(const Evaluator<double>& e, const glm::dvec3& p, double h);

}  // namespace sdfc
