#include "check/tolerance.h"

#include <algorithm>
#include <cmath>

namespace sdfc {

double TolerancePolicy::budget(const glm::dvec3& p) const {
  double m = 1.0 + scene_scale + std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  return ulps_per_unit * std::ldexp(1.0, -23) * m + static_cast<double>(uniform_rotations) * std::ldexp(1.0, -11) * m;
}

TolerancePolicy tolerance_policy(const Module& m) {
  TolerancePolicy t;
  std::vector<std::size_t> path(m.size(), 0);
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (n.is_shape) {
      std::size_t longest = 0;
      for (NodeId k : n.kids) longest = std::max(longest, path[k]);
      path[id] = longest + 1;
      continue;
    }
    if (n.is_const()) {
      for (double d : n.data) t.scene_scale = std::max(t.scene_scale, std::fabs(d));
    } else if (n.value_op() == ValueOp::Uniform) {
      for (double d : m.params[static_cast<std::size_t>(n.attrs[attr::kParam])].default_value)
        t.scene_scale = std::max(t.scene_scale, std::fabs(d));
    } else if (n.value_op() == ValueOp::RotAxisAngle || n.value_op() == ValueOp::RotEuler) {
      t.uniform_rotations += n.value_op() == ValueOp::RotEuler ? 3 : 1;
    }
  }
  t.path_length = path[m.root];
  t.ulps_per_unit = 32.0 + 8.0 * static_cast<double>(t.path_length);
  return t;
}

}  // namespace sdfc
