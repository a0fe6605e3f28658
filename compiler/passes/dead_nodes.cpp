// Dead-node elimination: keeps only what the root reaches. One backward sweep marks (children come
// before parents, so every user is seen before what it uses), one forward pass compacts.
#include "passes/pass.h"

namespace sdfc {

Module eliminate_dead_nodes(const Module& m) {
  std::vector<bool> live(m.size(), false);
  live[m.root] = true;
  for (NodeId id = static_cast<NodeId>(m.size()); id-- > 0;) {
    if (!live[id]) continue;
    for (NodeId a : m.node(id).args) live[a] = true;
    for (NodeId k : m.node(id).kids) live[k] = true;
  }
  Module out = m.fresh();
  out.reserve(m.size());
  std::vector<NodeId> map(m.size(), kNoNode);
  for (NodeId id = 0; id < m.size(); ++id) {
    if (!live[id]) continue;
    Node n = m.node(id);
    for (auto& a : n.args) a = map[a];
    for (auto& k : n.kids) k = map[k];
    map[id] = out.add(std::move(n), m.provenance(id));
  }
  out.root = map[m.root];
  return out;
}

}  // namespace sdfc
