// Scene → IR: each scene node becomes one shape node (iterate becomes its expansion); each numeric
// field becomes a value node, constant for literals and static params, uniform otherwise.
#include <cmath>
#include <map>

#include "ir/ir.h"
#include "support/task.h"

namespace sdfc {

namespace {

class Lowering {
 public:
  Lowering(const Scene& s, Module& m) : scene_(s), m_(m) {}

  // Coroutines (support/task.h), so that a graph 1,000 levels deep does not recurse on the native
  // stack: a node reaches its children with co_await shape(child).
  Task<NodeId> shape(int index) {
    auto it = memo_.find(index);
    if (it != memo_.end()) co_return it->second;
    const SceneNode& sn = scene_.nodes[static_cast<std::size_t>(index)];
    NodeId id = co_await lower_node(sn);
    if (sn.color.present) {  // the "color" member: a color node around the node
      Node paint = shape_node(KindId::Color);
      const std::string ptr = pointer_join(sn.pointer, "color");
      paint.args = {field_value(*kind_info(KindId::Color).field("color"), sn.color, ptr)};
      paint.kids = {id};
      id = m_.add(std::move(paint), ptr);
    }
    memo_[index] = id;
    co_return id;
  }

 private:
  const Scene& scene_;
  Module& m_;
  std::map<int, NodeId> memo_;
  // While a rotation's angles are lowered: constants (literals and static params) are reduced mod
  // 360 in double (fmod, exact) before they become float constants, so no evaluator turns a large
  // float angle into radians (1e6 degrees is 17453.293 radians, whose float ulp is 0.002). Uniform
  // angles are reduced in float where they are used (eval/value_math.h, sdfc_rotation_axis_angle).
  bool degrees_ = false;

  double constant_of(double v) const { return degrees_ ? std::fmod(v, 360.0) : v; }
  std::vector<double> constants_of(std::vector<double> v) const {
    for (double& d : v) d = constant_of(d);
    return v;
  }

  NodeId scalar(const Scalar& s, const std::string& ptr) {
    if (s.param < 0) return m_.constant_float(constant_of(s.literal), ptr);
    const Param& p = scene_.params[static_cast<std::size_t>(s.param)];
    if (p.is_static) return m_.constant_float(constant_of(p.default_value[0]), ptr);
    return uniform(s.param, ptr);
  }

  NodeId uniform(int param, const std::string& ptr) {
    const Param& p = scene_.params[static_cast<std::size_t>(param)];
    Node n;
    n.op = static_cast<std::uint16_t>(ValueOp::Uniform);
    n.type = p.type == ParamType::Float ? ValueType::Float : p.type == ParamType::Vec3 ? ValueType::Vec3 : ValueType::Vec3Array;
    n.attrs = {param};
    return m_.add(std::move(n), ptr);
  }

  NodeId field_value(const FieldSpec& spec, const FieldValue& fv, const std::string& ptr) {
    if (spec.type == FieldType::Float || spec.type == FieldType::Count) return scalar(fv.scalars.at(0), ptr);
    if (fv.vec_param >= 0) {
      const Param& p = scene_.params[static_cast<std::size_t>(fv.vec_param)];
      if (p.is_static) return m_.constant(ValueType::Vec3, constants_of(p.default_value), ptr);
      return uniform(fv.vec_param, ptr);
    }
    bool all_literal = true;
    for (const auto& s : fv.scalars) all_literal &= s.param < 0 || scene_.params[static_cast<std::size_t>(s.param)].is_static;
    if (all_literal) {
      std::vector<double> v;
      for (const auto& s : fv.scalars)
        v.push_back(s.param < 0 ? s.literal : scene_.params[static_cast<std::size_t>(s.param)].default_value[0]);
      return m_.constant(ValueType::Vec3, constants_of(v), ptr);
    }
    std::vector<NodeId> comps;
    for (const auto& s : fv.scalars) comps.push_back(scalar(s, ptr));
    return m_.value(ValueOp::MakeVec3, ValueType::Vec3, comps, ptr);
  }

  NodeId value_of(const SceneNode& sn, const std::string& name) {
    const FieldSpec* spec = sn.kind->field(name);
    return field_value(*spec, sn.field(name), pointer_join(sn.pointer, name));
  }
  NodeId degrees_of(const SceneNode& sn, const std::string& name) {
    degrees_ = true;
    NodeId v = value_of(sn, name);
    degrees_ = false;
    return v;
  }

  Task<NodeId> lower_node(const SceneNode& sn) {
    if (!sn.kind) throw InternalError("lowering a node that failed validation: " + sn.pointer);
    switch (sn.kind->id) {
      case KindId::Iterate: co_return co_await lower_iterate(sn);
      case KindId::Rotate: {
        Node n = shape_node(KindId::Rotate);
        NodeId matrix;
        if (sn.field("euler").present) {
          matrix = m_.value(ValueOp::RotEuler, ValueType::Mat3, {degrees_of(sn, "euler")}, sn.pointer);
        } else {
          matrix = m_.value(ValueOp::RotAxisAngle, ValueType::Mat3,
                            {value_of(sn, "axis"), degrees_of(sn, "angle")}, sn.pointer);
        }
        n.args = {matrix};
        NodeId child = co_await shape(sn.field("child").children.at(0));
        n.kids = {child};
        co_return m_.add(std::move(n), sn.pointer);
      }
      case KindId::Instances: {
        Node n = shape_node(KindId::Instances);
        n.args = {uniform_or_const_array(sn.field("positions").array_param, pointer_join(sn.pointer, "positions")),
                  value_of(sn, "k")};
        if (int colours = sn.field("colors").array_param; colours >= 0)
          n.args.push_back(uniform_or_const_array(colours, pointer_join(sn.pointer, "colors")));
        n.attrs = {sn.field("combine").choice, sn.field("kernel").choice};
        NodeId child = co_await shape(sn.field("child").children.at(0));
        n.kids = {child};
        co_return m_.add(std::move(n), sn.pointer);
      }
      case KindId::Divide: {
        // No box yet: passes/local_factors.cpp gives every divide its child's box (it has the bounds).
        Node n = shape_node(KindId::Divide);
        NodeId zero = m_.constant(ValueType::Vec3, {0.0, 0.0, 0.0}, sn.pointer);
        n.args = {value_of(sn, "factor"), zero, zero};
        n.attrs = {0};
        NodeId child = co_await shape(sn.field("child").children.at(0));
        n.kids = {child};
        co_return m_.add(std::move(n), sn.pointer);
      }
      default: break;
    }
    // The generic shape: value fields become args, enums and axes attrs, children kids, in field order.
    Node n = shape_node(sn.kind->id);
    for (std::size_t i = 0; i < sn.kind->fields.size(); ++i) {
      const FieldSpec& spec = sn.kind->fields[i];
      const FieldValue& fv = sn.fields[i];
      switch (spec.type) {
        case FieldType::Float:
        case FieldType::Vec3:
        case FieldType::Count:
        case FieldType::CountVec3: {
          const std::string ptr = pointer_join(sn.pointer, spec.name);
          // An angle's constants are reduced in double first, as a rotation's (degrees_of).
          NodeId v = spec.lowered == Lowered::SinCosDegrees ? degrees_of(sn, spec.name) : field_value(spec, fv, ptr);
          if (spec.lowered == Lowered::Normalized) v = m_.value(ValueOp::Normalize, ValueType::Vec3, {v}, ptr);
          if (spec.lowered == Lowered::SinCosDegrees) v = m_.value(ValueOp::SinCosDegrees, ValueType::Vec3, {v}, ptr);
          n.args.push_back(v);
          break;
        }
        case FieldType::Enum: n.attrs.push_back(fv.choice); break;
        case FieldType::Axes: n.attrs.push_back(static_cast<std::int32_t>(fv.axes)); break;
        case FieldType::Node:
        case FieldType::NodeList:
          for (int c : fv.children) n.kids.push_back(co_await shape(c));
          break;
        case FieldType::ArrayParam: throw InternalError("array param outside instances");
      }
    }
    co_return m_.add(std::move(n), sn.pointer);
  }

  NodeId uniform_or_const_array(int param, const std::string& ptr) {
    const Param& p = scene_.params[static_cast<std::size_t>(param)];
    if (p.is_static) return m_.constant(ValueType::Vec3Array, p.default_value, ptr);
    return uniform(param, ptr);
  }


  // iterate → combine(...combine(base, scale(s^0, body))..., scale(s^(count-1), body)).
  Task<NodeId> lower_iterate(const SceneNode& sn) {
    const std::string& ptr = sn.pointer;
    const Scalar& count_s = sn.field("count").scalars.at(0);
    double count = count_s.param < 0 ? count_s.literal : scene_.params[static_cast<std::size_t>(count_s.param)].default_value[0];
    NodeId acc = co_await shape(sn.field("base").children.at(0));
    NodeId body = co_await shape(sn.field("body").children.at(0));
    NodeId step = value_of(sn, "scale");
    NodeId k = value_of(sn, "k");
    static const KindId combine_kinds[] = {KindId::Union, KindId::Intersection, KindId::Subtraction,
                                           KindId::SmoothUnion, KindId::SmoothIntersection, KindId::SmoothSubtraction};
    KindId combine = combine_kinds[sn.field("combine").choice];
    bool smooth = sn.field("combine").choice >= 3;
    NodeId factor = m_.constant_float(1.0, ptr);
    for (int i = 0; i < static_cast<int>(count); ++i) {
      if (i > 0) factor = m_.value(ValueOp::Mul, ValueType::Float, {factor, step}, ptr);
      Node scaled = shape_node(KindId::Scale);
      scaled.args = {factor};
      scaled.kids = {body};
      NodeId scaled_id = m_.add(std::move(scaled), ptr);
      Node c = shape_node(combine);
      if (smooth) {
        c.args = {k};
        c.attrs = {sn.field("kernel").choice};
      }
      c.kids = {acc, scaled_id};
      acc = m_.add(std::move(c), ptr);
    }
    co_return acc;
  }
};

}  // namespace

Module lower_graph(const Scene& scene) {
  Module m;
  m.file = scene.file;
  m.params = scene.params;
  Lowering lowering(scene, m);
  m.root = run_task(lowering.shape(scene.root));
  verify_module(m, "lowering");
  return m;
}

}  // namespace sdfc
