// How many loop passes one call of the generated sceneSDF may run: an upper bound from the IR and
// the culling plan, counted as the code is written (glsl/shape_glsl.cpp, glsl/union_tables.cpp).
// Why it matters: Mesa's llvmpipe (the CI renderer) ends every loop of a shader invocation once
// their passes together reach 65,535 (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS: one counter for the
// invocation, a batch of fragments run in lanes), after which the shader's values are not the
// scene's: found by random graphs, 29 x 34 x 56 nested instances of a box frame (seed 40811), 0.054
// off. How llvmpipe counts, measured (tests/differential_test.cpp holds this bound to it): every pass
// through a loop, the one whose test fails included; that last pass runs the body with every lane
// masked off, so each loop inside it costs one pass more; a batch runs a loop while any of its
// lanes is in it, and an `if` body whatever the lanes' conditions.
#include "glsl/emit.h"

#include <algorithm>

namespace sdfc {

double loop_iterations(const Module& m, const CullPlan* plan) {
  // Children come before their parents in the IR, so one pass in id order has every child's count.
  // A child's masked run costs at most its count (each of its loops once), so a loop whose body
  // evaluates a child of count k runs at most (passes) * (1 + k) + k.
  std::vector<double> per_call(m.size(), 0.0);
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (!n.is_shape) continue;
    double kids = 0.0;
    for (NodeId k : n.kids) kids += per_call[k];
    double own = kids;
    if (n.kind() == KindId::Instances) {
      const Node& positions = m.node(n.args[0]);
      const double count = positions.is_const() ? static_cast<double>(positions.data.size() / 3)
                                                : static_cast<double>(m.params[static_cast<std::size_t>(positions.attrs[attr::kParam])].max_count);
      // The first copy, then a loop over the others (count - 1 passes and the failing one).
      own = kids + count * (1.0 + kids);
      if (const InstancesCulling* c = plan ? plan->find_instances(id) : nullptr) {
        // The groups' loop (a pass per group and the failing or breaking one), and in each of
        // those passes the group's loop: its failing pass at least, with the child masked.
        const double groups = static_cast<double>(c->group_count) + 1.0;
        own += groups + groups * (1.0 + kids);
      }
    } else if (const UnionCulling* u = plan ? plan->find(id) : nullptr) {
      // A table walks its boxes in a loop (each lane visits each box at most once, and the batch
      // loops while any lane walks) and runs each box's rows in another (as many passes as the
      // batch's longest leaf, plus the failing one, in every pass of the walk).
      double leaf_rows = 0.0, leaf_model = 0.0;
      for (const CullGroup& g : u->groups)
        if (g.left < 0 && g.right < 0) leaf_rows = std::max(leaf_rows, static_cast<double>(g.end - g.begin));
      for (const UnionTable& t : u->tables) {
        leaf_model = per_call[t.model];
        const double walk = static_cast<double>(u->groups.size()) + 1.0;
        own += walk + walk * (leaf_rows + 1.0) * (1.0 + leaf_model);
      }
    }
    per_call[id] = own;
  }
  return m.root == kNoNode ? 0.0 : per_call[m.root];
}

}  // namespace sdfc
