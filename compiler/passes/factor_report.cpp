// What costs (issue 28): every node whose Lipschitz factor is above 1, where local_factors.cpp
// divided it out, and whether it still reaches the root (then every ray of the scene steps
// distance / factor). `compile --stats` prints the sites; a factor above kRootFactorWarning reaching
// the root is a warning at load, naming the node.
#include <cmath>
#include <deque>

#include "passes/pass.h"
#include "support/float_format.h"

namespace sdfc {

std::vector<FactorSite> factor_sites(const Module& m) {
  std::vector<FactorSite> sites;
  if (m.root == kNoNode) return sites;
  const std::vector<double> factor = lipschitz_bounds(m);
  std::vector<std::vector<NodeId>> parents(m.size());
  for (NodeId id = 0; id < m.size(); ++id)
    for (NodeId k : m.node(id).kids) parents[k].push_back(id);
  std::vector<NodeId> seen(m.size(), kNoNode);  // the site that visited a node last
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (!n.is_shape || n.kind() == KindId::Divide) continue;
    double kids = n.kids.empty() ? 1.0 : 0.0;
    for (NodeId k : n.kids) kids = std::max(kids, factor[k]);
    // A site raises the factor above 1 itself (a stretch, a displace, a turn), not one that inherits it.
    if (!factor_above(factor[id]) || !factor_above(factor[id], kids)) continue;
    FactorSite site{id, factor[id], {}, false, kNoNode};
    // Up from the node, breadth first, each node once: a divide ends a path; reaching the root
    // without one carries the factor to the scene. The first node on the way that keeps its
    // children's factor (an offset, a blend) is why it was not divided lower.
    std::deque<NodeId> queue{id};
    seen[id] = id;
    while (!queue.empty()) {
      NodeId at = queue.front();
      queue.pop_front();
      if (at == m.root) site.reaches_root = true;
      for (NodeId p : parents[at]) {
        if (seen[p] == id) continue;
        seen[p] = id;
        const Node& pn = m.node(p);
        if (pn.kind() == KindId::Divide) {
          site.divided_at.push_back(p);
          continue;
        }
        if (site.kept_by == kNoNode && kind_info(pn.kind()).placement_for(pn.attrs) == FactorPlacement::Keeps) site.kept_by = p;
        queue.push_back(p);
      }
    }
    sites.push_back(std::move(site));
  }
  return sites;
}

void warn_root_factor(const Module& m, DiagnosticSink& sink) {
  const double root = scene_lipschitz(m);
  if (!(root > kRootFactorWarning)) return;
  const std::vector<FactorSite> sites = factor_sites(m);
  const FactorSite* worst = nullptr;
  for (const FactorSite& s : sites)
    if (s.reaches_root && (!worst || s.factor > worst->factor)) worst = &s;
  const std::string factor = std::isfinite(root) ? shortest_double(root) : std::string("unbounded");
  if (!worst) {
    sink.warning("/root", "the scene's Lipschitz factor is " + factor + ": every ray steps distance / " + factor,
                 "see `sdfc compile --stats` for the nodes that raise it");
    return;
  }
  const Node& n = m.node(worst->node);
  std::string why = worst->kept_by == kNoNode
                        ? "nothing above it can divide it out (no hard union, intersection or subtraction between it and the root)"
                        : "the " + kind_info(m.node(worst->kept_by).kind()).op + " at " + m.provenance(worst->kept_by) +
                              " above it reads its value, so it cannot be divided below that";
  sink.warning(m.provenance(worst->node),
               "this " + kind_info(n.kind()).op + "'s Lipschitz factor " + shortest_double(worst->factor) +
                   " reaches the root: every ray of the scene steps distance / " + factor + ", " + why,
               "put the part under a hard union, intersection or subtraction (each child is then divided by its own factor), or "
               "give a box, ellipsoid, cylinder or prism its stretched size instead of a stretch");
}

}  // namespace sdfc
