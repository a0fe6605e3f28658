// Algebraic simplification of shape nodes. Each rule keeps the field the same (up to rounding of
// merged constants):
//   identity transforms vanish: translate 0, rotate by the identity, scale 1, round 0,
//     repeat with every period 0, repeat_finite with one copy per axis;
//   chains merge: translate∘translate, rotate∘rotate, scale∘scale, round∘round, mirror∘mirror (same);
//   color(a, color(b, c)) = color(a, c) (the outer colour paints over the inner);
//   smooth blends with a constant k below the smallest normal float become the hard operation;
//   unions and intersections flatten nested ones of the same op, drop repeated children (min(a,a) = a),
//     and a single child stands for itself; subtraction drops repeated subtrahends.
#include <algorithm>
#include <unordered_set>

#include "passes/pass.h"

namespace sdfc {

namespace {

bool const_all(const Module& m, NodeId v, double value) {
  const Node& n = m.node(v);
  if (!n.is_const()) return false;
  return std::all_of(n.data.begin(), n.data.end(), [&](double d) { return d == value; });
}

bool const_identity3(const Module& m, NodeId v) {
  const Node& n = m.node(v);
  if (!n.is_const() || n.data.size() != 9) return false;
  for (int i = 0; i < 9; ++i)
    if (n.data[static_cast<std::size_t>(i)] != (i % 4 == 0 ? 1.0 : 0.0)) return false;
  return true;
}

bool const_below(const Module& m, NodeId v, double limit) {
  const Node& n = m.node(v);
  return n.is_const() && n.data.size() == 1 && n.data[0] < limit;
}

// Drops repeats of children from index `from` on, keeping the first occurrence's position.
std::vector<NodeId> unique_in_order(const std::vector<NodeId>& v, std::size_t from = 0) {
  std::vector<NodeId> out(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(from));
  std::unordered_set<NodeId> seen;
  for (std::size_t i = from; i < v.size(); ++i)
    if (seen.insert(v[i]).second) out.push_back(v[i]);
  return out;
}

NodeId simplify_shape(Module& out, Node n, const std::string& ptr) {
  auto kid = [&](std::size_t i) -> const Node& { return out.node(n.kids[i]); };
  switch (n.kind()) {
    case KindId::Translate:
      if (const_all(out, n.args[0], 0.0)) return n.kids[0];
      if (kid(0).is_shape && kid(0).kind() == KindId::Translate) {
        // translate(a, translate(b, c)) = translate(a + b, c)
        Node inner = kid(0);
        n.args[0] = out.value(ValueOp::Add, ValueType::Vec3, {n.args[0], inner.args[0]}, ptr);
        n.kids[0] = inner.kids[0];
      }
      break;
    case KindId::Rotate:
      if (const_identity3(out, n.args[0])) return n.kids[0];
      if (kid(0).kind() == KindId::Rotate) {
        // p2 = M2 * (M1 * p)
        Node inner = kid(0);
        n.args[0] = out.value(ValueOp::MatMul, ValueType::Mat3, {inner.args[0], n.args[0]}, ptr);
        n.kids[0] = inner.kids[0];
      }
      break;
    case KindId::Scale:
      if (const_all(out, n.args[0], 1.0)) return n.kids[0];
      if (kid(0).kind() == KindId::Scale) {
        Node inner = kid(0);
        n.args[0] = out.value(ValueOp::Mul, ValueType::Float, {n.args[0], inner.args[0]}, ptr);
        n.kids[0] = inner.kids[0];
      }
      break;
    case KindId::Round:
      if (const_all(out, n.args[0], 0.0)) return n.kids[0];
      if (kid(0).kind() == KindId::Round) {
        Node inner = kid(0);
        n.args[0] = out.value(ValueOp::Add, ValueType::Float, {n.args[0], inner.args[0]}, ptr);
        n.kids[0] = inner.kids[0];
      }
      break;
    case KindId::Mirror:
      // abs(abs(x - o) + o - o) + o = abs(x - o) + o: mirroring twice the same way is mirroring once.
      if (kid(0).kind() == KindId::Mirror && kid(0).attrs == n.attrs && kid(0).args == n.args) return n.kids[0];
      break;
    case KindId::Repeat:
      if (const_all(out, n.args[0], 0.0)) return n.kids[0];
      break;
    case KindId::RepeatFinite:
      if (const_all(out, n.args[1], 1.0) || const_all(out, n.args[0], 0.0)) return n.kids[0];
      break;
    case KindId::SmoothUnion:
    case KindId::SmoothIntersection:
    case KindId::SmoothSubtraction:
      if (const_below(out, n.args[0], kSmallestBlendRadius)) {
        n.op = static_cast<std::uint16_t>(n.kind() == KindId::SmoothUnion          ? KindId::Union
                                          : n.kind() == KindId::SmoothIntersection ? KindId::Intersection
                                                                                   : KindId::Subtraction);
        n.args.clear();
        n.attrs.clear();
        return simplify_shape(out, std::move(n), ptr);
      }
      if (n.kids.size() == 1) return n.kids[0];
      break;
    case KindId::Instances:
      if (n.attrs[attr::kCombine] == 1 && const_below(out, n.args[1], kSmallestBlendRadius)) {
        n.attrs[attr::kCombine] = 0;
        n.attrs[attr::kInstancesKernel] = 0;
        n.args[1] = out.constant_float(0.0, ptr);
      }
      break;
    case KindId::Union:
    case KindId::Intersection: {
      std::vector<NodeId> flat;
      for (NodeId k : n.kids) {
        const Node& c = out.node(k);
        if (c.kind() == n.kind()) flat.insert(flat.end(), c.kids.begin(), c.kids.end());
        else flat.push_back(k);
      }
      n.kids = unique_in_order(flat);
      if (n.kids.size() == 1) return n.kids[0];
      break;
    }
    case KindId::Subtraction:
      n.kids = unique_in_order(n.kids, 1);
      break;
    case KindId::Color:
      // The outer colour paints over the inner one: color(a, color(b, c)) = color(a, c).
      if (kid(0).kind() == KindId::Color) n.kids[0] = kid(0).kids[0];
      break;
    default: break;
  }
  return out.add(std::move(n), ptr);
}

}  // namespace

Module simplify(const Module& m) {
  return rebuild(m, [](Module& out, Node n, NodeId, const std::string& ptr) {
    if (!n.is_shape) return out.add(std::move(n), ptr);
    return simplify_shape(out, std::move(n), ptr);
  });
}

}  // namespace sdfc
