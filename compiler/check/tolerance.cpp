#include "check/tolerance.h"

#include <algorithm>
#include <cmath>

#include "eval/eval.h"

namespace sdfc {

double TolerancePolicy::budget(const glm::dvec3& p) const {
  double m = 1.0 + scene_scale + std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  return ulps_per_unit * std::ldexp(1.0, -23) * m + static_cast<double>(uniform_rotations) * std::ldexp(1.0, -11) * m;
}

TolerancePolicy tolerance_policy(const Module& m) {
  TolerancePolicy t;
  // Scale nodes multiply what lies beneath them: s * f(p / s) carries f's constants times s into
  // the result. So each constant counts at its magnitude times the product of the scale factors
  // above it (the largest over all paths). Found by random scenes: scale(1e6) of a union holding
  // another scale(1e6) makes distances of 1e12 that a budget from the largest constant (1e6) missed.
  std::vector<double> above(m.size(), 0.0);  // product of scale factors on the way down (0: unreached)
  above[m.root] = 1.0;
  const std::vector<std::vector<double>> values = value_defaults(m);
  auto value_of = [&](NodeId v) -> const std::vector<double>* { return &values[v]; };
  for (NodeId id = static_cast<NodeId>(m.size()); id-- > 0;) {  // parents come after their children
    const Node& n = m.node(id);
    if (!n.is_shape || above[id] == 0.0) continue;
    double factor = 1.0;
    if (n.kind() == KindId::Scale)
      if (const auto* f = value_of(n.args[0])) factor = std::max(1.0, std::fabs((*f)[0]));
    for (NodeId a : n.args)
      if (const auto* v = value_of(a))
        for (double d : *v) t.scene_scale = std::max(t.scene_scale, above[id] * std::fabs(d));
    for (NodeId k : n.kids) above[k] = std::max(above[k], above[id] * factor);
  }
  std::vector<std::size_t> path(m.size(), 0);
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (n.is_shape) {
      std::size_t longest = 0;
      for (NodeId k : n.kids) longest = std::max(longest, path[k]);
      path[id] = longest + 1;
    } else if (n.value_op() == ValueOp::RotAxisAngle || n.value_op() == ValueOp::RotEuler) {
      t.uniform_rotations += n.value_op() == ValueOp::RotEuler ? 3 : 1;
    }
  }
  t.path_length = path[m.root];
  t.ulps_per_unit = 32.0 + 8.0 * static_cast<double>(t.path_length);
  return t;
}

}  // namespace sdfc
