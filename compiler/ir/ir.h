#pragma once
// The IR: a hash-consed DAG in an arena. Children always precede their parents, so the node vector
// is already in topological order and passes are linear loops. Two kinds of node share the arena:
//  - value nodes (floats, vec3s, mat3s, arrays): point-independent, folded when constant;
//  - shape nodes (one per catalogue kind): a distance as a function of the point.
// Each node's JSON pointer lives in a side table (provenance), never inside the node, so equal nodes
// from different places in the scene are still one node.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "catalogue/catalogue.h"
#include "scene/scene.h"

namespace sdfc {

using NodeId = std::uint32_t;
constexpr NodeId kNoNode = 0xFFFFFFFFu;

enum class ValueType : std::uint8_t { Float, Vec3, Mat3, Vec3Array, Shape };
const char* value_type_name(ValueType t);

#define SDFC_VALUE_OPS(X)                                                                     \
  X(Const, "const") X(Uniform, "uniform") X(MakeVec3, "vec3") X(Add, "add") X(Mul, "mul")      \
  X(Normalize, "normalize") X(MatMul, "matmul") X(RotAxisAngle, "rotation_axis_angle")        \
  X(RotEuler, "rotation_euler") X(SinCosDegrees, "sincos_degrees")

enum class ValueOp : std::uint16_t {
#define SDFC_ENUM(id, name) id,
  SDFC_VALUE_OPS(SDFC_ENUM)
#undef SDFC_ENUM
};
const char* value_op_name(ValueOp op);

struct Node {
  bool is_shape = false;
  std::uint16_t op = 0;  // KindId when is_shape, else ValueOp
  ValueType type = ValueType::Shape;
  std::vector<std::int32_t> attrs;  // structural integers: enum choices, axis masks, param index
  std::vector<double> data;         // Const payload (column-major for mat3)
  std::vector<NodeId> args;         // value operands
  std::vector<NodeId> kids;         // shape children

  KindId kind() const { return static_cast<KindId>(op); }
  ValueOp value_op() const { return static_cast<ValueOp>(op); }
  bool is_const() const { return !is_shape && value_op() == ValueOp::Const; }
  bool operator==(const Node& o) const;
};

struct NodeHash {
  std::size_t operator()(const Node& n) const;
};

// Attribute layout of shape nodes (the index into Node::attrs).
namespace attr {
constexpr std::size_t kKernel = 0;   // smooth blends: Kernel
constexpr std::size_t kAxes = 0;     // mirror: bit mask
constexpr std::size_t kCombine = 0;  // instances: 0 union, 1 smooth union
constexpr std::size_t kInstancesKernel = 1;
constexpr std::size_t kParam = 0;    // uniform value: param index
}  // namespace attr

class Module {
 public:
  std::string file;
  std::vector<Param> params;
  NodeId root = kNoNode;

  // Returns the id of an equal node if there is one, else appends `n`. `pointer` is kept for new nodes.
  NodeId add(Node n, const std::string& pointer);
  const Node& node(NodeId id) const { return nodes_[id]; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::string& provenance(NodeId id) const { return provenance_[id]; }
  std::size_t size() const { return nodes_.size(); }
  std::size_t shape_count() const;

  // Convenience constructors for value nodes.
  NodeId constant(ValueType t, std::vector<double> data, const std::string& pointer);
  NodeId constant_float(double v, const std::string& pointer) { return constant(ValueType::Float, {v}, pointer); }
  NodeId value(ValueOp op, ValueType t, std::vector<NodeId> args, const std::string& pointer);

  // An empty module with the same file and params, for passes that rebuild.
  Module fresh() const;
  // Room for n nodes without rehashing or regrowing (passes rebuild modules of known size).
  void reserve(std::size_t n);

 private:
  std::vector<Node> nodes_;
  std::vector<std::string> provenance_;
  // Hash-consing: a node's NodeHash → the ids with that hash (compared in full on lookup). Keyed by
  // the hash rather than a copy of the node, so each node is stored once and the module copies and
  // moves as plain data.
  std::unordered_multimap<std::size_t, NodeId> index_;
};

// A shape node of kind k with these args and children (attrs, where the kind has any, are the
// caller's to add): what lowering and the passes that write new shapes build.
Node shape_node(KindId k, std::vector<NodeId> args = {}, std::vector<NodeId> kids = {});

// Names of a shape node's args, for the printer and for emitters (e.g. {"offset"} for translate).
const std::vector<std::string>& shape_arg_names(KindId k);

// The IR as text, one node per line: "%3 = translate offset=%2 child=%1   ; /root".
std::string print_module(const Module& m, bool with_provenance = true);

// Scene → IR, node for node. Expands iterate nodes; folds static params into constants. The field a
// scene means is this graph's after the lowering passes (passes/pass.h, lower_scene).
Module lower_graph(const Scene& scene);

// Whether the scene has colour: a color node, or instances with colours (spec/nodes.md, "Colour").
// A scene without colour gets no colour function and is drawn in kDefaultColour.
bool uses_colour(const Module& m);

// Whether the field has a divide node (spec/nodes.md, "Local Lipschitz factors"): its values near a
// divided part are bounds that fall short of the distance by up to the part's factor.
bool has_divide(const Module& m);

// Checks the invariants every pass must keep (children before parents, operand types, arities).
// Throws InternalError naming the broken node.
void verify_module(const Module& m, const std::string& after);

}  // namespace sdfc
