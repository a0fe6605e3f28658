// instances (one child at every position of a vec3_array param) and iterate (expanded by lowering).
// The instances loop, its culling by groups of positions and its colours are the backends' own
// form (eval/eval.cpp, glsl/instances_glsl.cpp): this file gives the entry, the rules and the
// tolerance hook.
#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using V3d = cpu::V3<double>;

namespace {

// Each position is a branch: a translate to it, then the blend into the value so far.
void instances_tolerance(ToleranceSite& s, std::size_t) {
  const auto& pos = s.args->values("positions");
  double k = s.args->attr("combine") == 1 ? std::fabs(s.args->f("k")) : 0.0;
  s.m = 1.0 + s.mq;
  for (std::size_t j = 0; j + 2 < pos.size(); j += 3) {
    V3d to = s.q - V3d(pos[j], pos[j + 1], pos[j + 2]);
    s.branch(0, to, 1.0, 8.0 * ToleranceSite::kUlp * (1.0 + ToleranceSite::max_abs(to) + k));
  }
}

// The child moved to every position (the hull of the positions), a union or a smooth union of
// array_count copies.
Bounds instances_bounds(const BoundsInput& in) {
  if (in.array_empty) return Bounds::nowhere();
  Bounds b = shifted(in.kids[0], in.args[0]);
  if (in.attrs[0] != 1 || b.empty) return b;
  double reach = smooth_reach(in.attrs[1], in.args[1][0].hi, in.array_count);
  if (!std::isfinite(reach)) return Bounds::unbounded();
  return reach > 0 ? b.inflated(reach / b.growth) : b;
}

}  // namespace

SDFC_KIND(Instances, "instances", 24);
template <> NodeKind define_kind<KindId::Instances>() {
  NodeKind k{KindId::Instances, "instances", Category::Instances,
               "one child placed at every position of a vec3_array param, combined",
               "union: min over i of child(p - positions[i]); smooth_union: smin folded over i",
               Exactness::Bound, "as union or smooth_union",
               {{"positions", FieldType::ArrayParam, true, {}, {}, {}, {}, 0, "name of a vec3_array param"},
                {"combine", FieldType::Enum, false, {}, {}, {"union", "smooth_union"}, "union", 0, "how the copies combine"},
                blend_k(), kernel(), child(),
                {"colors", FieldType::ArrayParam, false, {}, kColour, {}, {}, 0,
                 "name of a vec3_array param of colours (each component in [0, 1]): copy i takes colour i mod their count"}}};
  k.ir_args = {"positions", "k", "colors"};
  k.ir_args_set = true;
  k.ir_attrs = {"combine", "kernel"};
  k.colour_args = {"colors"};
  k.bounds = instances_bounds;
  k.bounds_doc = "the child's box moved over the positions' hull (smooth: grown by the reach)";
  k.tolerance = instances_tolerance;
  // A hard union of copies divides its child as a union divides each child; a smooth one reads the
  // copies' values and keeps the child's factor.
  k.placement_of = [](const std::vector<std::int32_t>& attrs) {
    return attrs.at(0) == 0 ? FactorPlacement::DividesEach : FactorPlacement::Keeps;
  };
  k.cpu.form = Form::Instances;
  return k;
}

SDFC_KIND(Iterate, "iterate", 25);
template <> NodeKind define_kind<KindId::Iterate>() {
  NodeKind k{KindId::Iterate, "iterate", Category::Iterate,
               "expands to combine(...combine(combine(base, body_0), body_1)..., body_{count-1}), "
               "body_i = body scaled by scale^i",
               "d = base; for i in 0..count-1: d = combine(d, scale(scale^i, body))", Exactness::Bound,
               "as its expansion",
               {{"count", FieldType::Count, true, {}, Range{0.0, double(kMaxIterateCount)}, {}, {}, 0, "number of iterations"},
                {"base", FieldType::Node, true, {}, {}, {}, {}, 0, "the starting shape"},
                {"body", FieldType::Node, true, {}, {}, {}, {}, 0, "the shape combined at each iteration"},
                {"combine", FieldType::Enum, false, {}, {},
                 {"union", "intersection", "subtraction", "smooth_union", "smooth_intersection", "smooth_subtraction"},
                 "subtraction", 0, "how each iteration's body combines with the result so far"},
                flt_opt("scale", 1.0, kScaleFactor, "uniform scale applied to the body per iteration; scale^(count-1) must stay within [1e-6, 1e6]"),
                blend_k(), kernel()}};
  k.ir_args = {};
  k.ir_args_set = true;
  k.cpu.form = Form::Expanded;  // lowering expands it (ir/lower.cpp): no bounds, bodies or tolerance
  return k;
}

}  // namespace sdfc
