// Stretches folded into the kinds closed under them (issue 28): a stretch's factor max(s) / min(s)
// slows every ray near the part (local_factors.cpp divides it there), but a box stretched is a box,
// and then the part costs nothing at all. Each rule gives the same surface; the value becomes the
// kind's own (an exact box distance instead of max(s) times the box's at p / s), which is why this
// runs in lowering, before the field `check` holds every stage to is fixed (passes/pass.h,
// lower_scene):
//   box(h)                      -> box(h s)                 exact
//   ellipsoid(r), sphere(r)     -> ellipsoid(r s)           the ellipsoid's 1-Lipschitz bound
//   capped_cylinder, hex_prism, octagon_prism, tri_prism (along y), s.x = s.z constant
//                               -> the same kind, radius s.x, half_height s.y
//   stretch(s, s, s)            -> scale(s)                 the same value
//   translate(o, c)             -> translate(o s, stretch(c))      the same value
//   union / intersection / subtraction of children -> of stretched children (max(s) > 0 commutes
//                                                     with min and max), each folded if it can be
// A stretch the rules do not reach stays, and is divided locally.
#include <array>

#include "passes/pass.h"

namespace sdfc {

namespace {

// How far a stretch is pushed through translates and booleans: a bound on the recursion (nested
// booleans of a generated scene can be a thousand deep), far past what a scene's parts nest.
constexpr int kMaxPushDepth = 8;

class StretchFolder {
 public:
  StretchFolder(Module& out, const std::string& ptr) : out_(out), ptr_(ptr) {}

  NodeId stretched(NodeId factor, NodeId child, int depth) {
    const Node& s = out_.node(factor);
    const bool constant = s.is_const();
    const std::array<double, 3> c = constant ? std::array<double, 3>{s.data[0], s.data[1], s.data[2]} : std::array<double, 3>{};
    if (constant && c[0] == c[1] && c[1] == c[2]) return with(KindId::Scale, {out_.constant_float(c[0], ptr_)}, {child});
    const Node k = out_.node(child);  // a copy: adding nodes below moves the arena
    switch (k.kind()) {
      case KindId::Box: return with(KindId::Box, {times(k.args[0], factor)}, {});
      case KindId::Ellipsoid: return with(KindId::Ellipsoid, {times(k.args[0], factor)}, {});
      case KindId::Sphere:
        // The ellipsoid divides by its radii: only a sphere that is not a point.
        if (!out_.node(k.args[0]).is_const() || !(out_.node(k.args[0]).data[0] > 0)) break;
        return with(KindId::Ellipsoid, {times(k.args[0], factor)}, {});
      case KindId::CappedCylinder:
      case KindId::HexPrism:
      case KindId::OctagonPrism:
      case KindId::TriPrism: {
        if (!constant || c[0] != c[2]) break;
        // capped_cylinder's fields are (half_height, radius); the prisms' (radius, half_height).
        const bool height_first = k.kind() == KindId::CappedCylinder;
        const NodeId height = k.args[height_first ? 0 : 1], radius = k.args[height_first ? 1 : 0];
        const NodeId h = times(height, out_.constant_float(c[1], ptr_)), r = times(radius, out_.constant_float(c[0], ptr_));
        return with(k.kind(), height_first ? std::vector<NodeId>{h, r} : std::vector<NodeId>{r, h}, {});
      }
      case KindId::Translate:
        if (depth >= kMaxPushDepth) break;
        return with(KindId::Translate, {times(k.args[0], factor)}, {stretched(factor, k.kids[0], depth + 1)});
      case KindId::Union:
      case KindId::Intersection:
      case KindId::Subtraction: {
        if (depth >= kMaxPushDepth) break;
        std::vector<NodeId> kids;
        for (NodeId g : k.kids) kids.push_back(stretched(factor, g, depth + 1));
        return with(k.kind(), {}, kids);
      }
      default: break;
    }
    return with(KindId::Stretch, {factor}, {child});
  }

 private:
  NodeId times(NodeId a, NodeId b) {
    const ValueType t = out_.node(a).type == ValueType::Vec3 || out_.node(b).type == ValueType::Vec3 ? ValueType::Vec3 : ValueType::Float;
    return out_.value(ValueOp::Mul, t, {a, b}, ptr_);
  }
  NodeId with(KindId kind, std::vector<NodeId> args, std::vector<NodeId> kids) {
    return out_.add(shape_node(kind, std::move(args), std::move(kids)), ptr_);
  }

  Module& out_;
  const std::string& ptr_;
};

}  // namespace

Module fold_stretches(const Module& m) {
  bool any = false;
  for (const Node& n : m.nodes()) any = any || (n.is_shape && n.kind() == KindId::Stretch);
  if (!any) return m;
  // The products stay value nodes (folded by the optimizer, as every lowered constant is).
  Module out = rebuild(m, [](Module& o, Node n, NodeId, const std::string& ptr) {
    if (!n.is_shape || n.kind() != KindId::Stretch) return o.add(std::move(n), ptr);
    return StretchFolder(o, ptr).stretched(n.args[0], n.kids[0], 0);
  });
  return eliminate_dead_nodes(out);
}

}  // namespace sdfc
