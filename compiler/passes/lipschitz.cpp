// Lipschitz analysis: an upper bound L on the gradient norm of every shape node's field, so a
// sphere tracer can step d / L and never pass through a surface. Each kind multiplies the largest
// bound of its children by its catalogue factor (NodeKind::lipschitz_rule, 1 where unset); every kind in the
// catalogue has factor 1 but the deformations, whose rules (NodeKind::lipschitz_rule) compute theirs
// from their args' ranges:
//  - exact primitives are distances (L = 1); the ellipsoid's bound is built to be 1-Lipschitz;
//  - min, max and negation keep L (union, intersection, subtraction, instances);
//  - the smooth kernels' partial derivatives are non-negative and sum to 1, so a blend of L-Lipschitz
//    fields is L-Lipschitz;
//  - translate and rotate are isometries; scale(s) is s * child(p / s), 1 * L; round and onion
//    subtract a constant after (at most) an abs;
//  - mirror's abs fold is 1-Lipschitz in p; repeat's mod fold is an isometry within each cell.
//  - stretch multiplies by max(factor) / min(factor), displace adds |amplitude| * frequency
//    (catalogue.cpp, lipschitz_rules, says why).
// Repetition is the one caveat: across a cell border the field jumps unless the child is symmetric
// and fits its cell (spec/nodes.md), which no gradient bound can express. The analysis bounds the
// field inside cells; tests/lipschitz_test.cpp samples gradient norms of every kind against it.
#include <memory>

#include "passes/pass.h"

namespace sdfc {


std::vector<double> lipschitz_bounds(const Module& m) {
  std::vector<double> bound(m.size(), 0.0);
  std::unique_ptr<BoundsAnalysis> ranges;  // only for scenes with a kind whose rule reads its args
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (!n.is_shape) continue;
    double kids = n.kids.empty() ? 1.0 : 0.0;
    for (NodeId k : n.kids) kids = std::max(kids, bound[k]);
    const NodeKind& kind = kind_info(n.kind());
    if (kind.lipschitz_rule) {
      if (!ranges) ranges = std::make_unique<BoundsAnalysis>(analyze_bounds(m));
      bound[id] = kind.lipschitz_rule(ranges->input(m, id), kids);
    } else {
      bound[id] = kids;
    }
  }
  return bound;
}

double scene_lipschitz(const Module& m) { return lipschitz_bounds(m)[m.root]; }

}  // namespace sdfc
