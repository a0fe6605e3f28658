// The field without the shapes that depend on some params: each shape node one of whose values
// uses such a param (a uniform of it, directly or through value ops) becomes an empty shape, whose
// distance is kFarDistance everywhere (an instances node with no positions), and the operators
// above it treat it as any far shape: a union drops it, a subtraction keeps its base, an
// intersection with it is empty. The physics runtime collides bodies with the scene this way,
// without the shapes the bodies themselves drive (runtime/physics/scene_collider.h).
#include <algorithm>

#include "passes/pass.h"

namespace sdfc {

namespace {

NodeId empty_shape(Module& out, const std::string& pointer) {
  Node leaf;
  leaf.is_shape = true;
  leaf.op = static_cast<std::uint16_t>(KindId::Sphere);
  leaf.args = {out.constant_float(1.0, pointer)};
  NodeId child = out.add(std::move(leaf), pointer);
  Node n;
  n.is_shape = true;
  n.op = static_cast<std::uint16_t>(KindId::Instances);
  n.args = {out.constant(ValueType::Vec3Array, {}, pointer), out.constant_float(0.0, pointer)};
  n.attrs = {0, 0};
  n.kids = {child};
  return out.add(std::move(n), pointer);
}

}  // namespace

Module without_params(const Module& m, const std::vector<int>& params) {
  std::vector<bool> uses(m.size(), false);  // the node's value depends on one of `params`
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (!n.is_shape && n.value_op() == ValueOp::Uniform)
      uses[id] = std::find(params.begin(), params.end(), n.attrs[attr::kParam]) != params.end();
    // A shape painted by the params is not driven by them: colours shape no distance.
    for (std::size_t i = 0; i < n.args.size(); ++i)
      if (!(n.is_shape && is_colour_arg(n.kind(), i))) uses[id] = uses[id] || uses[n.args[i]];
  }
  Module out = rebuild(m, [&](Module& o, Node n, NodeId old, const std::string& pointer) {
    if (m.node(old).is_shape && uses[old]) return empty_shape(o, pointer);
    return o.add(std::move(n), pointer);
  });
  verify_module(out, "without-params");
  return eliminate_dead_nodes(out);
}

}  // namespace sdfc
