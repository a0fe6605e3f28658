#pragma once
// Optimization passes: each is Module in, Module out, in its own file, and keeps the field the
// module describes (up to float rounding of folded constants). The pipeline verifies the IR
// after every pass.
#include <functional>
#include <string>
#include <vector>

#include "ir/ir.h"
#include "support/diagnostics.h"

namespace sdfc {

// Scene → the IR of the field it means (spec/nodes.md): the graph (ir/ir.h, lower_graph), its
// stretches folded into the kinds closed under them, and its local Lipschitz factors divided out
// where that keeps its shape. Every later stage (the optimizer, the shader, `check`) keeps this field.
Module lower_scene(const Scene& scene);
// The lowering passes, each in its own file: values change, the surface does not.
Module fold_stretches(const Module& m);
Module place_local_factors(const Module& m);

Module constant_fold(const Module& m);
Module simplify(const Module& m);
Module eliminate_dead_nodes(const Module& m);

// Analysis: per node, an upper bound on the gradient norm of its field (0 for value nodes).
std::vector<double> lipschitz_bounds(const Module& m);
double scene_lipschitz(const Module& m);

// Analysis: per shape node, a conservative box outside which its value is at least growth times the
// distance to the box (catalogue/bounds.h); unbounded for value nodes.
std::vector<Bounds> shape_bounds(const Module& m);
Bounds scene_bounds(const Module& m);

// The bounds analysis whole: every value node's range and every shape node's box, and what a kind's
// rule sees of a node (its args' ranges, its children's boxes): the bounds rules and the Lipschitz
// rules (NodeKind::lipschitz_rule) read the same.
struct BoundsAnalysis {
  std::vector<std::vector<Interval>> ranges;
  std::vector<Bounds> bounds;
  BoundsInput input(const Module& m, NodeId id) const;
};
BoundsAnalysis analyze_bounds(const Module& m);

// The field without every shape whose values use one of `params` (param indices): those shapes are
// empty (distance kFarDistance), as if absent from the scene. For the physics runtime's collision
// with the scene: the bodies' own shapes are not obstacles to them.
Module without_params(const Module& m, const std::vector<int>& params);

// The field without its colours (color nodes become their children, instances lose their
// colours): what the distance function is written from.
Module without_colour(const Module& m);

// The load-time warnings that read the IR, from one lowering (only for a scene with a kind that has a
// Lipschitz rule: the turns and the other deformations, divide): warn_turns_beyond_radius on the graph,
// warn_root_factor on the lowered field.
void warn_from_ir(const Scene& scene, DiagnosticSink& sink);
// Warns (into `sink`, at the node's pointer) for each twist or bend of the graph (lower_graph) whose
// largest radius is smaller than its child's box's reach from the axis: past the radius the child is
// not turned but continued straight out, so it silently becomes another shape.
void warn_turns_beyond_radius(const Module& graph, DiagnosticSink& sink);

// Where the Lipschitz factors above 1 arise (passes/factor_report.cpp): each node that raises one
// itself (a stretch, a displace, a turn), the divides above it that divide it out, and whether it
// still reaches the root; `kept_by`: the first node above it that keeps its children's factor (an
// offset, a blend: why it was not divided lower), kNoNode if none.
// Whether a Lipschitz factor is above `than` by more than the rounding of the rules' products and
// quotients (a divide by exactly a child's factor gives 1 to within it): what the placement divides
// and what the report calls a factor above 1 agree.
inline bool factor_above(double factor, double than = 1.0) { return factor > than * (1.0 + 1e-9); }

struct FactorSite {
  NodeId node;
  double factor;
  std::vector<NodeId> divided_at;
  bool reaches_root;
  NodeId kept_by;
};
std::vector<FactorSite> factor_sites(const Module& m);
// Warns (into `sink`, at the node's pointer) when the factor of the lowered field (lower_scene) is
// above this: every ray then steps at most half the distance, and the node that carries it is named.
inline constexpr double kRootFactorWarning = 2.0;
void warn_root_factor(const Module& lowered, DiagnosticSink& sink);

struct PassStats {
  std::string pass;
  std::size_t nodes_before, nodes_after;
  std::size_t shapes_before, shapes_after;
};

// Runs constant folding and simplification until nothing changes (at most a few rounds), then
// dead-node elimination. Appends one PassStats per pass run.
Module optimize(const Module& m, std::vector<PassStats>* stats = nullptr);

// A rebuild helper for passes: visits the old nodes in order with operands already remapped, and
// lets `rewrite` return the id of the node that replaces each (by default the node itself, re-added).
using RewriteFn = std::function<NodeId(Module& out, Node remapped, NodeId old_id, const std::string& pointer)>;
Module rebuild(const Module& m, const RewriteFn& rewrite);

}  // namespace sdfc
