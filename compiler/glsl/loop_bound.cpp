// How many loop iterations one call of the generated sceneSDF may run: an upper bound from the IR
// and the culling plan, counted as the code is written (glsl/kinds_glsl.cpp, glsl/union_tables.cpp):
// every pass through a loop's test, the failing one included, and every loop inside the body of
// each evaluation of a child. Why it matters: Mesa's llvmpipe (the CI renderer) ends every loop of a
// shader invocation once their passes together reach 65,535 (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS,
// one counter for the invocation), after which the shader's values are not the scene's: found by
// random graphs, 29 x 34 x 56 nested instances of a box frame (seed 40811), 0.054 off.
#include "glsl/emit.h"

#include <algorithm>

namespace sdfc {

double loop_iterations(const Module& m, const CullPlan* plan) {
  // Children come before their parents in the IR, so one pass in id order has every child's count.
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
      own = count * kids + count;  // each copy's child, and the loop's tests
      if (const InstancesCulling* c = plan ? plan->find_instances(id) : nullptr)
        own += 2.0 * static_cast<double>(c->group_count);  // the groups' loop, and each group's failing test
    } else if (const UnionCulling* u = plan ? plan->find(id) : nullptr) {
      // A table's loop passes each of its boxes at most once, and each box's rows loop once more
      // than its rows.
      for (const UnionTable& t : u->tables) own += 2.0 * static_cast<double>(u->groups.size()) + static_cast<double>(t.end - t.begin);
    }
    per_call[id] = own;
  }
  return m.root == kNoNode ? 0.0 : per_call[m.root];
}

}  // namespace sdfc
