// The warning for a twist or bend whose radius is smaller than its child's reach from the axis
// (issue 26): past the radius the child is not turned but continued straight out from the disc
// (spec/nodes.md, "twist and bend"), so the part of the child beyond it becomes another shape, and
// nothing else says so. An analysis of the graph as written (lower_graph): the children's boxes are
// the bounds pass's.
#include <cmath>
#include <set>

#include "passes/pass.h"
#include "support/float_format.h"

namespace sdfc {

void warn_turns_beyond_radius(const Module& m, DiagnosticSink& sink) {
  bool any = false;
  for (const Node& n : m.nodes()) any = any || (n.is_shape && (n.kind() == KindId::Twist || n.kind() == KindId::Bend));
  if (!any) return;
  const BoundsAnalysis analysis = analyze_bounds(m);
  std::set<std::string> warned;  // an iterate's copies share their node's pointer: one warning each
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (!n.is_shape || (n.kind() != KindId::Twist && n.kind() != KindId::Bend)) continue;
    const bool twist = n.kind() == KindId::Twist;
    const int a = 0, b = twist ? 2 : 1;  // the plane the slices turn in (bounds_rules::turn_bounds)
    const Bounds& child = analysis.bounds[n.kids[0]];
    if (child.empty) continue;
    const double ra = std::max(std::fabs(child.lo[a]), std::fabs(child.hi[a]));
    const double rb = std::max(std::fabs(child.lo[b]), std::fabs(child.hi[b]));
    const double reach = std::sqrt(ra * ra + rb * rb);
    // The largest radius the node can have: a param's maximum (a smaller value is the user's choice
    // at run time, which the slider's range says).
    const double radius = analysis.input(m, id).args[1][0].hi;
    if (reach <= radius || !warned.insert(m.provenance(id)).second) continue;
    const std::string plane = twist ? "xz" : "xy";
    sink.warning(m.provenance(id),
                 std::string(twist ? "twist" : "bend") + " radius " + shortest_double(radius) + " is smaller than its child's reach from the " +
                     (twist ? "y" : "z") + " axis, " + (std::isfinite(reach) ? shortest_double(reach) : std::string("unbounded")) +
                     " (the corner of its box in " + plane + "): past the radius the child is continued straight out, not turned, so it " +
                     "becomes another shape there",
                 "make radius at least the child's reach");
  }
}

}  // namespace sdfc
