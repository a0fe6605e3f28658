#include "ir/ir.h"

#include <cstring>

namespace sdfc {

const char* value_type_name(ValueType t) {
  switch (t) {
    case ValueType::Float: return "float";
    case ValueType::Vec3: return "vec3";
    case ValueType::Mat3: return "mat3";
    case ValueType::Vec3Array: return "vec3[]";
    case ValueType::Shape: return "shape";
  }
  return "?";
}

const char* value_op_name(ValueOp op) {
  switch (op) {
#define SDFC_CASE(id, name) case ValueOp::id: return name;
    SDFC_VALUE_OPS(SDFC_CASE)
#undef SDFC_CASE
  }
  return "?";
}

bool Node::operator==(const Node& o) const {
  // Constants compare by bit pattern, as they hash: -0.0 and 0.0 stay distinct.
  return is_shape == o.is_shape && op == o.op && type == o.type && attrs == o.attrs && args == o.args &&
         kids == o.kids && data.size() == o.data.size() &&
         (data.empty() || std::memcmp(data.data(), o.data.data(), data.size() * sizeof(double)) == 0);
}

std::size_t NodeHash::operator()(const Node& n) const {
  std::uint64_t h = 1469598103934665603ull;
  // splitmix64's finalizer per word: constants that differ only in low mantissa bits must still
  // land in different buckets.
  auto mix = [&h](std::uint64_t v) {
    std::uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    h = z ^ (z >> 31);
  };
  mix(n.is_shape);
  mix(n.op);
  mix(static_cast<std::uint64_t>(n.type));
  for (auto a : n.attrs) mix(static_cast<std::uint64_t>(a));
  for (double d : n.data) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    mix(bits);
  }
  mix(0xA5);
  for (auto a : n.args) mix(a);
  mix(0x5A);
  for (auto k : n.kids) mix(k);
  return static_cast<std::size_t>(h);
}

NodeId Module::add(Node n, const std::string& pointer) {
  for (NodeId a : n.args)
    if (a >= nodes_.size()) throw InternalError("node operand %" + std::to_string(a) + " does not exist yet");
  for (NodeId k : n.kids)
    if (k >= nodes_.size()) throw InternalError("node child %" + std::to_string(k) + " does not exist yet");
  const std::size_t hash = NodeHash{}(n);
  auto [first, last] = index_.equal_range(hash);
  for (auto it = first; it != last; ++it)
    if (nodes_[it->second] == n) return it->second;
  NodeId id = static_cast<NodeId>(nodes_.size());
  index_.emplace(hash, id);
  nodes_.push_back(std::move(n));
  provenance_.push_back(pointer);
  return id;
}

std::size_t Module::shape_count() const {
  std::size_t n = 0;
  for (const auto& node : nodes_) n += node.is_shape;
  return n;
}

NodeId Module::constant(ValueType t, std::vector<double> data, const std::string& pointer) {
  Node n;
  n.op = static_cast<std::uint16_t>(ValueOp::Const);
  n.type = t;
  n.data = std::move(data);
  return add(std::move(n), pointer);
}

NodeId Module::value(ValueOp op, ValueType t, std::vector<NodeId> args, const std::string& pointer) {
  Node n;
  n.op = static_cast<std::uint16_t>(op);
  n.type = t;
  n.args = std::move(args);
  return add(std::move(n), pointer);
}

Module Module::fresh() const {
  Module m;
  m.file = file;
  m.params = params;
  return m;
}

void Module::reserve(std::size_t n) {
  nodes_.reserve(n);
  provenance_.reserve(n);
  index_.reserve(n);
}

// The kind's IR args (NodeKind::ir_args: its number fields unless lowering derives others).
const std::vector<std::string>& shape_arg_names(KindId k) { return kind_info(k).ir_args; }

namespace {
std::size_t value_arity(ValueOp op) {
  switch (op) {
    case ValueOp::Const:
    case ValueOp::Uniform: return 0;
    case ValueOp::Normalize:
    case ValueOp::RotEuler:
    case ValueOp::SinCosDegrees: return 1;
    case ValueOp::Add:
    case ValueOp::Mul:
    case ValueOp::MatMul:
    case ValueOp::RotAxisAngle: return 2;
    case ValueOp::MakeVec3: return 3;
  }
  return 0;
}
}  // namespace

Node shape_node(KindId k, std::vector<NodeId> args, std::vector<NodeId> kids) {
  Node n;
  n.is_shape = true;
  n.op = static_cast<std::uint16_t>(k);
  n.type = ValueType::Shape;
  n.args = std::move(args);
  n.kids = std::move(kids);
  return n;
}

bool uses_colour(const Module& m) {
  for (const Node& n : m.nodes())
    if (n.is_shape && (n.kind() == KindId::Color || (n.kind() == KindId::Instances && n.args.size() > 2))) return true;
  return false;
}

bool has_divide(const Module& m) {
  for (const Node& n : m.nodes())
    if (n.is_shape && n.kind() == KindId::Divide) return true;
  return false;
}

void verify_module(const Module& m, const std::string& after) {
  auto fail = [&](NodeId id, const std::string& what) {
    throw InternalError("IR invalid after " + after + ": %" + std::to_string(id) + " " + what);
  };
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    for (NodeId a : n.args) {
      if (a >= id) fail(id, "uses a later node as an operand");
      if (m.node(a).is_shape) fail(id, "has a shape as a value operand");
    }
    for (NodeId k : n.kids) {
      if (k >= id) fail(id, "uses a later node as a child");
      if (!m.node(k).is_shape) fail(id, "has a value as a shape child");
    }
    if (n.is_shape) {
      if (n.kind() == KindId::Iterate) fail(id, "is an iterate node, which lowering must expand");
      const std::size_t arity = shape_arg_names(n.kind()).size();
      // The last of an instances node's args, its colours, is optional.
      const bool optional_last = n.kind() == KindId::Instances && n.args.size() + 1 == arity;
      if (n.args.size() != arity && !optional_last) fail(id, "has the wrong number of args");
    } else {
      if (n.args.size() != value_arity(n.value_op())) fail(id, "has the wrong number of operands");
      if (!n.kids.empty()) fail(id, "is a value with children");
      if (n.value_op() == ValueOp::Uniform &&
          (n.attrs.size() != 1 || n.attrs[0] < 0 || static_cast<std::size_t>(n.attrs[0]) >= m.params.size()))
        fail(id, "names no param");
    }
  }
  if (m.root == kNoNode || m.root >= m.size() || !m.node(m.root).is_shape) throw InternalError("IR invalid after " + after + ": no root shape");
}

}  // namespace sdfc
