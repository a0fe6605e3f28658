// Local Lipschitz factors (issue 28, spec/nodes.md "Local Lipschitz factors"): a factor above 1 is
// a property of the part it arises in, not of the scene, so it is divided out where that keeps the
// scene's shape, instead of dividing every step of every ray by the scene's largest factor.
//
// Dividing a field by a positive constant keeps its sign and its zero set. A hard boolean's result
// depends on its children's signs and zero sets alone (min, max and negation), so each child can be
// divided by its own factor: min(a, b / L_b) has the surface min(a, b) has, and is 1-Lipschitz where
// a is. That holds only where every node above, up to the root, also depends on its children's zero
// sets alone (FactorPlacement::PassesThrough: the point maps that scale the value by a positive
// constant, the folds, colour); under an offset, a blend, a displacement or a turn's continuation the
// children's values shape the result, so the subtree there keeps its factor as a whole and is divided
// at the nearest boolean above. The scene's factor stays 1 unless such a node carries one to the root.
//
// A node reachable both from a place where division is exact and from one where it is not is written
// twice: divided inside for the first, as it was for the second (hash-consing merges the versions
// that turn out equal). Every divide (the scene's own too) is given its child's box (kinds/divide.cpp):
// far from the part the value is the box's distance, not child / L.
#include <cmath>

#include "passes/pass.h"

namespace sdfc {

namespace {

// The largest factor or box coordinate written into a divide: well inside float's range, where the
// shader's constants and its box distances stay finite.
constexpr double kLargestWritten = 1e30;

class Placement {
 public:
  explicit Placement(const Module& m) : m_(m), analysis_(analyze_bounds(m)), out_(m.fresh()) {}

  Module run() {
    const std::size_t n = m_.size();
    out_.reserve(2 * n);
    plain_.assign(n, kNoNode);
    exact_.assign(n, kNoNode);
    plain_factor_.assign(n, 1.0);
    exact_factor_.assign(n, 1.0);
    // Where division is exact: the root, and the children of nodes there that pass it through or
    // divide each child. Parents follow children in the arena, so one backward loop marks them all.
    std::vector<char> exact_context(n, 0);
    exact_context[m_.root] = 1;
    for (NodeId id = static_cast<NodeId>(n); id-- > 0;) {
      const Node& node = m_.node(id);
      if (!exact_context[id] || !node.is_shape) continue;
      if (placement(node) != FactorPlacement::Keeps)
        for (NodeId k : node.kids) exact_context[k] = 1;
    }
    for (NodeId id = 0; id < n; ++id) {
      const Node& node = m_.node(id);
      if (!node.is_shape) {
        Node v = node;
        for (auto& a : v.args) a = plain_[a];
        plain_[id] = out_.add(std::move(v), m_.provenance(id));
        continue;
      }
      std::vector<NodeId> kids;
      std::vector<double> factors;
      for (NodeId k : node.kids) kids.push_back(plain_[k]), factors.push_back(plain_factor_[k]);
      plain_[id] = add_shape(id, kids, factors, plain_factor_[id]);
      if (!exact_context[id]) continue;
      switch (placement(node)) {
        case FactorPlacement::Keeps:
          exact_[id] = plain_[id];
          exact_factor_[id] = plain_factor_[id];
          break;
        case FactorPlacement::PassesThrough:
          kids.clear(), factors.clear();
          for (NodeId k : node.kids) kids.push_back(exact_[k]), factors.push_back(exact_factor_[k]);
          exact_[id] = add_shape(id, kids, factors, exact_factor_[id]);
          break;
        case FactorPlacement::DividesEach:
          kids.clear(), factors.clear();
          for (NodeId k : node.kids) {
            // An unbounded factor (a param without a range) would divide the part to 0: kept.
            // (and one past float's range would print as inf): kept.
            const bool divide = factor_above(exact_factor_[k]) && exact_factor_[k] <= kLargestWritten;
            kids.push_back(divide ? divided(k) : exact_[k]);
            factors.push_back(divide ? 1.0 : exact_factor_[k]);
          }
          exact_[id] = add_shape(id, kids, factors, exact_factor_[id]);
          break;
      }
    }
    out_.root = exact_[m_.root];
    verify_module(out_, "local-factors");
    return eliminate_dead_nodes(out_);
  }

 private:
  FactorPlacement placement(const Node& n) const { return kind_info(n.kind()).placement_for(n.attrs); }

  // The node with these children, its factor from its kind's rule over theirs; a divide gets its
  // child's box.
  NodeId add_shape(NodeId id, const std::vector<NodeId>& kids, const std::vector<double>& factors, double& factor) {
    Node n = m_.node(id);
    for (auto& a : n.args) a = plain_[a];
    n.kids = kids;
    double largest = n.kids.empty() ? 1.0 : 0.0;
    for (double f : factors) largest = std::max(largest, f);
    const NodeKind& kind = kind_info(n.kind());
    if (n.kind() == KindId::Divide && n.attrs[0] == 0) give_box(n, m_.node(id).kids[0], m_.provenance(id));
    factor = kind.lipschitz_rule ? kind.lipschitz_rule(input_of(id, n), largest) : largest;
    return out_.add(std::move(n), m_.provenance(id));
  }

  // What the kind's rule sees: the analysis' input of the original node, with the divide's box attr.
  BoundsInput input_of(NodeId id, const Node& n) const {
    BoundsInput in = analysis_.input(m_, id);
    in.attrs = n.attrs;
    return in;
  }

  // The exact-context version of `child` divided by its factor, at the child's place in the scene.
  NodeId divided(NodeId child) {
    const std::string& ptr = m_.provenance(child);
    // The factor as a float no smaller than it (the shader divides by the float): still a bound.
    const float f = static_cast<float>(exact_factor_[child]);
    const double factor = f < exact_factor_[child] ? std::nextafter(f, INFINITY) : f;
    Node n = shape_node(KindId::Divide, {out_.constant_float(factor, ptr), kNoNode, kNoNode}, {exact_[child]});
    n.attrs = {0};
    give_box(n, child, ptr);
    return out_.add(std::move(n), ptr);
  }

  // The child's box, where it is bounded on every axis (an unbounded side gives no distance to it).
  void give_box(Node& divide, NodeId original_child, const std::string& ptr) {
    const Bounds& b = analysis_.bounds[original_child];
    bool boxed = b.bounded_all();
    for (int a = 0; a < 3 && boxed; ++a) boxed = std::fabs(b.lo[a]) <= kLargestWritten && std::fabs(b.hi[a]) <= kLargestWritten;
    divide.attrs = {boxed ? 1 : 0};
    divide.args[1] = out_.constant(ValueType::Vec3, boxed ? std::vector<double>{b.lo[0], b.lo[1], b.lo[2]} : std::vector<double>{0, 0, 0}, ptr);
    divide.args[2] = out_.constant(ValueType::Vec3, boxed ? std::vector<double>{b.hi[0], b.hi[1], b.hi[2]} : std::vector<double>{0, 0, 0}, ptr);
  }

  const Module& m_;
  const BoundsAnalysis analysis_;
  Module out_;
  std::vector<NodeId> plain_, exact_;
  std::vector<double> plain_factor_, exact_factor_;
};

}  // namespace

Module place_local_factors(const Module& m) {
  // Only a kind with a rule raises a factor (and only a divide needs a box): the other scenes, most
  // of them, skip the bounds analysis and the rebuild.
  bool any = false;
  for (const Node& n : m.nodes()) any = any || (n.is_shape && kind_info(n.kind()).lipschitz_rule);
  if (m.root == kNoNode || !any) return m;
  return Placement(m).run();
}

}  // namespace sdfc
