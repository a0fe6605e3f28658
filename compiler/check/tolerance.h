#pragma once
// The tolerance policy for comparing a float evaluation (the shader, or the float interpreter) with
// the double-precision reference. Derivation in spec/tolerance.md.
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "ir/ir.h"

namespace sdfc {

struct PathBudget;  // the per-node data of the walk (tolerance.cpp)

struct TolerancePolicy {
  double scene_scale = 0;        // S: the largest magnitude among the constants and param values, each times the scale factors above it (reported; sizes the sample box)
  std::size_t path_length = 0;   // L: shape nodes on the longest root-to-leaf path of the evaluated IR
  std::size_t uniform_rotations = 0;  // rotations computed in the evaluated IR from values (sin/cos)

  // The budget at p for a float evaluation of the IR this policy was made from, against a reference
  // value `reference` at p:
  //   32 * 2^-23 * (1 + |reference|) + max(1, L(root)) * ||float_point(p) - p||  +  W(root, p)
  // where W walks the IR from the root at p, mapping the point through each transform as the
  // evaluator does (in double), and W(X, q) = own(X, q) + max over X's branches of
  // factor * W(child, q_child) (factor: |s| below a scale node, else 1), with
  //   own(X, q) = max(1, L(X)) * (8 * 2^-23 * M(X, q) + sens(X, q) * E(X) + 2^-11 * rotations(X) * (1 + |q|))
  //               + D(X, q)  (L: the node's Lipschitz bound; D: a displacement's sines)
  //   M(X, q)   = 1 + |q| + C(X)  (C: the largest magnitude among X's values), for a translate
  //               1 + |q - offset| (an instance: 1 + |q - position| + k)
  //   E(X)      = the largest |float value - double value| among X's values, as the float
  //               evaluator computes them; sens = 6 (1 + |q|) for values that multiply the point
  //               (rotation matrices, plane normals), 3 (1 + |q|) / |s| for scale factors, 2 else.
  // |v| is the largest component. See spec/tolerance.md.
  double budget(const glm::dvec3& p, double reference) const;
  // The same at many points (the reference values beside them), over `threads` threads (0: all);
  // `unresolved`, when given, gets 1 for each point no float evaluation can place (resolvable).
  std::vector<double> budgets(const std::vector<glm::dvec3>& points, const std::vector<double>& reference,
                              unsigned threads = 0, std::vector<char>* unresolved = nullptr) const;
  // Whether float can place p in the cells of every repetition on its walked paths: false where the
  // point's float error (what the walk's nodes may move it by, as in own() above) reaches half of a
  // fold's period along an axis with cell borders there. Such points are beyond what any float
  // evaluation can promise (the cell, and so the value, is arbitrary) and are reported apart.
  bool resolvable(const glm::dvec3& p) const;
  // The largest magnitude on the walked paths at p (factor times M): the distance float rounding
  // inside the evaluation can move a point, in ulps of it (the neighbours of differential.h).
  double magnitude(const glm::dvec3& p) const;
  // Magnitudes of the reference past which the comparison is relative: 1e30 "nothing here" values
  // compare equal when both sides are at least this large.
  static constexpr double kFar = 1e29;

  std::shared_ptr<const PathBudget> paths;  // set by tolerance_policy
};

// p with each coordinate rounded to the nearest float: the point a float evaluation reads. Out of
// line and through a volatile float, because GCC 12.2 (Debian 12.2.0-14) at -O2 vectorizes
// {double(float(p.x)), double(float(p.y)), double(float(p.z))} into p.x and p.y unchanged and z
// alone rounded (one cvtsd2ss in the object code), so the check's points were not floats and the
// budget's rounding term read 0 for x and y (issue 26: a union translated by (1e4, -1e4, 1e4),
// 2.2e-4 off at y rounded by 3.8e-4, against a budget of 1.5e-5).
glm::dvec3 float_point(const glm::dvec3& p);

// The policy for a float evaluation of `m` (the IR that evaluator runs: the optimized module for the
// shader and the float interpreter, the lowered one for the unoptimized interpreter).
TolerancePolicy tolerance_policy(const Module& m);

}  // namespace sdfc
