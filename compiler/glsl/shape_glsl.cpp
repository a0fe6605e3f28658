// The GLSL of each shape node: its kind's body (compiler/kinds/) written through KindEmitter, and the
// forms the emitter writes itself: a union's culled walk and the instances loop. Also the helpers of
// the value ops (rotations, sines of angles) and of union tables.
#include <algorithm>

#include "glsl/emit.h"
#include "kinds/common.h"
#include "support/diagnostics.h"
#include "support/float_format.h"

namespace sdfc {

const std::vector<HelperSource>& value_helper_sources() {
  // Listed in output order: a helper comes after the helpers it calls.
  static const std::vector<HelperSource> helpers = {
      {"sdfc_safe_normalize", {}, R"(// Scaled by the largest component first, so tiny vectors do not underflow; 0 gives +y.
vec3 sdfc_safe_normalize(vec3 v) {
  float m = max(abs(v.x), max(abs(v.y), abs(v.z)));
  if (!(m > 0.0)) return vec3(0.0, 1.0, 0.0);
  vec3 w = v / m;
  return w / length(w);
})"},
      {"sdfc_rotation_axis_angle", {"sdfc_safe_normalize"}, R"(// The matrix applied to points: the child turns by +degrees about axis.
// The angle is reduced mod 360 first: 1e6 degrees read as radians is 17453.293, its ulp a visible turn.
mat3 sdfc_rotation_axis_angle(vec3 axis, float degrees) {
  vec3 k = sdfc_safe_normalize(axis);
  float r = mod(degrees, 360.0) * 0.0174532924;
  float c = cos(r);
  float s = sin(r);
  float t = 1.0 - c;
  return mat3(c + t * k.x * k.x, -s * k.z + t * k.y * k.x, s * k.y + t * k.z * k.x,
              s * k.z + t * k.x * k.y, c + t * k.y * k.y, -s * k.x + t * k.z * k.y,
              -s * k.y + t * k.x * k.z, s * k.x + t * k.y * k.z, c + t * k.z * k.z);
})"},
      {"sdfc_rotation_euler", {"sdfc_rotation_axis_angle"}, R"(mat3 sdfc_rotation_euler(vec3 degrees) {
  return sdfc_rotation_axis_angle(vec3(1.0, 0.0, 0.0), degrees.x) *
         sdfc_rotation_axis_angle(vec3(0.0, 1.0, 0.0), degrees.y) *
         sdfc_rotation_axis_angle(vec3(0.0, 0.0, 1.0), degrees.z);
})"},
      {"sdfc_sincos_degrees", {}, R"(// sin and cos of an angle in degrees, reduced mod 360 first (as the rotations are).
vec3 sdfc_sincos_degrees(float degrees) {
  float r = mod(degrees, 360.0) * 0.0174532924;
  return vec3(sin(r), cos(r), 0.0);
})"},
      {"sdfc_table_texel", {}, R"(// Texel i of the union tables' texture (rows of 1024 texels: spec/nodes.md, "Union tables").
vec4 sdfc_table_texel(int i) {
  return texelFetch(sdfc_tables, ivec2(i & 1023, i >> 10), 0);
})"},
  };
  return helpers;
}

const std::vector<HelperSource>& helper_sources() {
  // Output order: the helpers kinds share, the value ops', then each kind's in KindId order. A
  // helper's dependencies come before it (the catalogue test checks).
  static const std::vector<HelperSource> all = [] {
    std::vector<HelperSource> v = common_glsl_helpers();
    for (const auto& h : value_helper_sources()) v.push_back(h);
    for (const auto& k : catalogue())
      for (const auto& h : k.glsl.helpers) v.push_back(h);
    return v;
  }();
  return all;
}

namespace {

// A union culled by its plan (passes/culling.h), as the evaluator walks it (eval/eval.cpp): the
// first child seeds the value; each group's children are evaluated only where the group's box is
// within reach of the value so far.
Task<std::string> culled_union(GlslWriter& w, NodeId id, std::string p, const UnionCulling& plan) {
  const Node& n = w.node(id);
  bool smooth = n.kind() == KindId::SmoothUnion;
  const char* smin = smooth ? smin_helper(n.attrs[attr::kKernel]) : "";
  std::string k = smooth ? w.value(n.args[0]) : "";
  if (smooth) w.use_helper(smin);
  w.use_helper("sdfc_box_distance");
  std::string acc = w.dist(co_await w.shape(n.kids[plan.order[0]], p), id);
  std::string allowance = plan.reach > 0 ? acc + " + " + glsl_literal(plan.reach) : acc;
  for (std::int32_t root : plan.roots) {
    if (const UnionTable* table = plan.table_at(root)) {
      co_await emit_union_table(w, id, p, plan, *table, acc);
      continue;
    }
    // Depth first, left before right; an explicit stack of (group, entering) keeps it iterative.
    std::vector<std::pair<std::int32_t, bool>> pending{{root, true}};
    while (!pending.empty()) {
      auto [gi, entering] = pending.back();
      pending.pop_back();
      const CullGroup& g = plan.groups[static_cast<std::size_t>(gi)];
      if (!entering) {
        if (!g.box.always) w.close_block(id);
        continue;
      }
      if (!g.box.always) {
        std::string d = "sdfc_box_distance(" + p + ", " + glsl_vec3_literal(g.box.lo) + ", " + glsl_vec3_literal(g.box.hi) + ")";
        if (g.box.growth != 1.0f) d = glsl_float(g.box.growth) + " * " + d;
        w.open_block("if (" + d + " <= max(" + allowance + ", 0.0))", id);
      }
      pending.push_back({gi, false});
      if (g.left >= 0) {
        pending.push_back({g.right, true});
        pending.push_back({g.left, true});
        continue;
      }
      for (std::uint32_t c = g.begin; c < g.end; ++c) {
        std::string di = co_await w.shape(n.kids[plan.order[c]], p);
        w.statement(acc + " = " + (smooth ? std::string(smin) + "(" + acc + ", " + di + ", " + k + ")" : "min(" + acc + ", " + di + ")") + ";", id);
      }
    }
  }
  co_return acc;
}

std::string call(GlslWriter& w, const std::string& helper, const std::string& p, const Node& n) {
  w.use_helper(helper);
  std::string s = helper + "(" + p;
  for (NodeId a : n.args) s += ", " + w.value(a);
  return s + ")";
}

// One shape node's view of the writer, for its kind's GLSL body.
class NodeEmitter final : public KindEmitter {
 public:
  NodeEmitter(GlslWriter& w, NodeId id) : w_(w), id_(id), n_(w.node(id)), kind_(kind_info(n_.kind())) {}
  std::string arg(std::string_view name) override { return w_.value(arg_id(name)); }
  bool arg_is(std::string_view name, const std::vector<double>& components) override {
    const NodeId a = arg_id(name);
    const Node& v = w_.node(a);
    return v.is_const() && !w_.overridden(a) && v.data == components;
  }
  std::int32_t attr(std::string_view name) override {
    for (std::size_t i = 0; i < kind_.ir_attrs.size(); ++i)
      if (kind_.ir_attrs[i] == name) return n_.attrs[i];
    throw InternalError(kind_.op + " has no attr named " + std::string(name));
  }
  std::size_t child_count() override { return n_.kids.size(); }
  Task<std::string> child(std::size_t i, std::string p) override { return w_.shape(n_.kids[i], std::move(p)); }
  std::string call(const std::string& helper, const std::string& p) override { return sdfc::call(w_, helper, p, n_); }
  std::string point(const std::string& expr) override { return w_.point(expr, id_); }
  std::string dist(const std::string& expr) override { return w_.dist(expr, id_); }
  std::string fresh(const std::string& prefix) override { return w_.fresh(prefix); }
  void statement(const std::string& text) override { w_.statement(text, id_); }
  void use_helper(const std::string& name) override { w_.use_helper(name); }
  bool has_precise() override { return w_.target() == Target::Glsl410 || w_.target() == Target::Vulkan450; }
  bool colour_mode() override { return w_.colour_mode(); }
  std::string colour() override { return w_.colour(); }
  void set_colour(std::string expr) override { w_.set_colour(std::move(expr)); }
  std::string colour_var(const std::string& expr) override { return w_.colour_var(expr, id_); }
  bool culled() override { return w_.culling(id_) != nullptr; }
  Task<std::string> culled_fold(std::string p) override { return culled_union(w_, id_, std::move(p), *w_.culling(id_)); }

 private:
  NodeId arg_id(std::string_view name) const {
    for (std::size_t i = 0; i < kind_.ir_args.size() && i < n_.args.size(); ++i)
      if (kind_.ir_args[i] == name) return n_.args[i];
    throw InternalError(kind_.op + " has no arg named " + std::string(name));
  }
  GlslWriter& w_;
  NodeId id_;
  const Node& n_;
  const NodeKind& kind_;
};

std::string default_colour() { return glsl_vec3_literal(kDefaultColour); }

// One child at every position: the first seeds the accumulator and a loop combines the rest.
Task<std::string> emit_instances(GlslWriter& w, NodeId id, std::string p) {
  const Node& n = w.node(id);
  const Node& positions = w.node(n.args[0]);
  if (positions.is_const() && positions.data.empty()) {
    w.set_colour(default_colour());  // an empty set of instances is nowhere, in no colour
    co_return w.dist("1e+30", id);
  }
  std::string arr = w.value(n.args[0]);
  std::string bound;
  if (positions.is_const()) {
    std::size_t count = positions.data.size() / 3;
    bound = std::to_string(count);
  } else {
    const Param& param = w.module().params[static_cast<std::size_t>(positions.attrs[attr::kParam])];
    // The runtime may set fewer active positions than the array holds, never more.
    bound = "min(" + uniform_count_name(param) + ", " + std::to_string(param.max_count) + ")";
  }
  bool smooth = n.attrs[attr::kCombine] == 1;
  std::string k = smooth ? w.value(n.args[1]) : "";
  const char* smin = smin_helper(n.attrs[attr::kInstancesKernel]);
  if (smooth) w.use_helper(smin);
  // The first instance seeds the accumulator and the loop combines the rest; combining into
  // 1e+30 first would give the same values, but llvmpipe runs this form about 10% faster on
  // the bouncy balls (docs/benchmarks.md). The child's code appears twice: it is usually a
  // primitive. The evaluator (eval.cpp) folds in the same order.
  // A constant array has at least one entry here, so it needs neither the count nor the branch.
  std::string acc = w.dist("1e+30", id);
  // The colour function: the colour so far beside the distance so far, each copy's colour its
  // entry of the colours array, or else the child's.
  const bool colour = w.colour_mode();
  // Copy i takes colour i mod their count: a constant array's length, or a uniform one's active
  // count (at least 1: an array set to none reads its unset entry 0).
  const bool has_colours = colour && n.args.size() > 2;  // sceneSDF reads none
  const bool const_colours = has_colours && w.node(n.args[2]).is_const();
  const std::string colours = !has_colours ? "" : const_colours ? w.array_global(n.args[2], "sdfc_colours") : w.value(n.args[2]);
  std::string colour_count;
  if (!colours.empty()) {
    const Node& c = w.node(n.args[2]);
    colour_count = const_colours ? std::to_string(c.data.size() / 3)
                                 : "max(min(" + uniform_count_name(w.module().params[static_cast<std::size_t>(c.attrs[attr::kParam])]) +
                                       ", " + std::to_string(w.module().params[static_cast<std::size_t>(c.attrs[attr::kParam])].max_count) + "), 1)";
  }
  const std::string col = colour ? w.colour_var(default_colour(), id) : "";
  auto copy_colour = [&](const std::string& index) {
    if (colours.empty()) return w.colour();
    return colours + "[" + (index == "0" || colour_count == "1" ? "0" : index + " % " + colour_count) + "]";
  };
  // Folds copy `di` (colour `ci`) into the value so far.
  auto fold = [&](const std::string& di, const std::string& ci) {
    if (!colour) {
      w.statement(acc + " = " + (smooth ? std::string(smin) + "(" + acc + ", " + di + ", " + k + ")" : "min(" + acc + ", " + di + ")") + ";", id);
    } else if (!smooth) {
      w.statement("if (" + di + " < " + acc + ") { " + acc + " = " + di + "; " + col + " = " + ci + "; }", id);
    } else {
      const char* weight = smin_weight_helper(n.attrs[attr::kInstancesKernel]);
      w.use_helper(weight);
      std::string mixed = w.colour_var("mix(" + ci + ", " + col + ", " + weight + "(" + acc + ", " + di + ", " + k + "))", id);
      w.statement(acc + " = " + smin + "(" + acc + ", " + di + ", " + k + ");", id);
      w.statement(col + " = " + mixed + ";", id);
    }
  };
  if (!positions.is_const()) {
    std::string n_active = w.fresh("n");
    w.statement("int " + n_active + " = " + bound + ";", id);
    w.open_block("if (" + n_active + " > 0)", id);
    bound = n_active;
  }
  std::string first = co_await w.shape(n.kids[0], w.point(p + " - " + arr + "[0]", id));
  w.statement(acc + " = " + first + ";", id);
  if (colour) w.statement(col + " = " + copy_colour("0") + ";", id);
  if (const InstancesCulling* plan = w.instances_culling(id)) {
    // Groups of consecutive positions, each visited where its box (the hull of its positions
    // grown by the child's box) is within reach; the fold keeps the array's order.
    w.use_helper("sdfc_box_distance");
    std::string groups = w.instance_groups(n.args[0], *plan);
    std::string g = w.fresh("g"), first_i = w.fresh("i"), i = w.fresh("i");
    std::string size = std::to_string(plan->group_size);
    w.open_block("for (int " + g + " = 0; " + g + " < " + std::to_string(plan->group_count) + "; ++" + g + ")", id);
    w.statement("int " + first_i + " = " + g + " * " + size + ";", id);
    w.statement("if (" + first_i + " >= " + bound + ") break;", id);
    std::string test = "sdfc_box_distance(" + p + ", " + groups + "[2 * " + g + "] + " + glsl_vec3_literal(plan->child.lo) + ", " +
                       groups + "[2 * " + g + " + 1] + " + glsl_vec3_literal(plan->child.hi) + ")";
    if (plan->child.growth != 1.0f) test = glsl_float(plan->child.growth) + " * " + test;
    std::string allowance = plan->reach > 0 ? acc + " + " + glsl_literal(plan->reach) : acc;
    w.open_block("if (" + test + " <= max(" + allowance + ", 0.0))", id);
    w.open_block("for (int " + i + " = max(" + first_i + ", 1); " + i + " < min(" + first_i + " + " + size + ", " + bound +
                     "); ++" + i + ")", id);
    std::string di = co_await w.shape(n.kids[0], w.point(p + " - " + arr + "[" + i + "]", id));
    fold(di, copy_colour(i));
    w.close_block(id);
    w.close_block(id);
    w.close_block(id);
  } else if (bound != "1") {
    std::string i = w.fresh("i");
    w.open_block("for (int " + i + " = 1; " + i + " < " + bound + "; ++" + i + ")", id);
    std::string di = co_await w.shape(n.kids[0], w.point(p + " - " + arr + "[" + i + "]", id));
    fold(di, copy_colour(i));
    w.close_block(id);
  }
  if (!positions.is_const()) w.close_block(id);
  w.set_colour(colour ? col : default_colour());
  co_return acc;
}

}  // namespace

// Each form's code co_returns the node's distance variable; children are reached with co_await w.shape.
Task<std::string> emit_shape_kind(GlslWriter& w, NodeId id, std::string p) {
  const Node& n = w.node(id);
  const NodeKind& kind = kind_info(n.kind());
  switch (kind.cpu.form) {
    case Form::Leaf:
    case Form::Map:
    case Form::Fold: {
      if (!kind.glsl.call.empty()) co_return w.dist(call(w, kind.glsl.call, p, n), id);
      NodeEmitter e(w, id);
      co_return co_await kind.glsl.emit(e, std::move(p));
    }
    case Form::Instances: co_return co_await emit_instances(w, id, std::move(p));
    case Form::Expanded: break;
  }
  throw InternalError("no GLSL for " + kind.op + ", which lowering expands");
}

}  // namespace sdfc
