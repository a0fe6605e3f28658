#include "passes/pass.h"

namespace sdfc {

Module rebuild(const Module& m, const RewriteFn& rewrite) {
  Module out = m.fresh();
  out.reserve(m.size());
  std::vector<NodeId> map(m.size(), kNoNode);
  for (NodeId id = 0; id < m.size(); ++id) {
    Node n = m.node(id);
    for (auto& a : n.args) a = map[a];
    for (auto& k : n.kids) k = map[k];
    map[id] = rewrite(out, std::move(n), id, m.provenance(id));
  }
  out.root = map[m.root];
  return out;
}

namespace {
Module lowering_passes(const Module& graph) {
  Module m = fold_stretches(graph);
  verify_module(m, "fold-stretches");
  return place_local_factors(m);
}
}  // namespace

Module lower_scene(const Scene& scene) { return lowering_passes(lower_graph(scene)); }

void warn_from_ir(const Scene& scene, DiagnosticSink& sink) {
  bool any = false;
  for (const SceneNode& n : scene.nodes) any = any || (n.kind && n.kind->lipschitz_rule);
  if (!any) return;  // lowering before the compile costs a large scene's time: only where it can warn
  const Module graph = lower_graph(scene);
  warn_turns_beyond_radius(graph, sink);
  warn_root_factor(lowering_passes(graph), sink);
}

Module optimize(const Module& input, std::vector<PassStats>* stats) {
  Module m = input;
  auto run = [&](const char* name, Module (*pass)(const Module&)) {
    Module next = pass(m);
    verify_module(next, name);
    if (stats) stats->push_back({name, m.size(), next.size(), m.shape_count(), next.shape_count()});
    bool changed = next.root != m.root || next.nodes() != m.nodes();
    m = std::move(next);
    return changed;
  };
  // Simplification exposes new constants (merged offsets) and folding exposes new identities
  // (an offset that sums to zero), so the two alternate until neither changes anything.
  for (int round = 0; round < 6; ++round) {
    bool changed = run("constant-fold", constant_fold);
    changed |= run("simplify", simplify);
    changed |= run("dead-nodes", eliminate_dead_nodes);
    if (!changed) break;
  }
  return m;
}

}  // namespace sdfc
