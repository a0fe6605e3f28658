// divide: the child's value divided by a factor of at least 1, and never below the distance to the
// child's box. The compiler writes one above each part whose Lipschitz factor L exceeds 1 wherever
// dividing by L keeps the scene's shape (passes/local_factors.cpp, spec/nodes.md, "Local Lipschitz
// factors"); a scene may write one itself, for a part it knows to overestimate.
//
// Why it is a bound: an L-Lipschitz field that is 0 exactly on its surface is at most L times the
// distance to it, so child / L never overestimates; the surface lies inside the child's box, so the
// distance to the box never overestimates either, outside the shape. The larger of two bounds is a
// bound, and far from the part it is the box's distance, not child / L: rays that pass far from a
// divided part step as if it were not divided (issue 28).
#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace cpu;

namespace {

// Inside the box the box says nothing (its distance is 0 there): child / factor. Outside it the child
// is positive, so the box's distance is taken whatever the sign of child / factor: a test of the
// point against the box, not of the child's sign, which float can get wrong where the child's
// value is tiny (an ellipsoid of radii 1e-30 is -5e-31 in float 5 units from its box, where the
// box says 5.36: the fuzzer's seed 217).
struct DivideBody {
  template <typename T> static auto from_child(const Args<T>& a) {
    return [f = a.f("factor"), boxed = a.attr("box") != 0, lo = a.v3("lo"), hi = a.v3("hi")](V3<T> p, T d) {
      T v = d / f;
      if (!boxed) return v;
      T b = box_distance(p, lo, hi);
      if (!(b > T(0))) return v;
      // The box's distance is the child's surface's bound: with colour, the child's colour.
      if constexpr (is_coloured<T>) return v < b ? with_value(v, b.v) : v;
      else return max_(v, b);
    };
  }
};

Task<std::string> emit_divide(KindEmitter& w, std::string p) {
  std::string f = w.arg("factor");
  std::string d = co_await w.child(0, p);
  std::string v = w.dist(d + " / " + f);
  if (w.attr("box") != 0) {
    w.use_helper("sdfc_box_distance");
    const std::string b = w.dist("sdfc_box_distance(" + p + ", " + w.arg("lo") + ", " + w.arg("hi") + ")");
    w.statement("if (" + b + " > 0.0) " + v + " = max(" + v + ", " + b + ");");
  }
  co_return v;
}

// One division (correctly rounded on both sides) and, where the box wins, a box distance of the
// node's point: the default rounding of its magnitude covers both. The child's error is divided.
void divide_tolerance(ToleranceSite& s, std::size_t) {
  s.maps_point = false;
  s.branch(0, s.q, 1.0 / s.args->f("factor"));
}

// value >= child / factor >= (growth / factor) distance(p, box) outside the child's box. With its
// own box [lo, hi] (the child's box when the divide was given it, which holds the child's surface, so
// the child is positive outside it): value >= distance(p, [lo, hi]) there, growth 1. The child's box
// as the analysis finds it later (after optimization) may be tighter than [lo, hi]: the node's box
// is its own.
Bounds divide_bounds(const BoundsInput& in) {
  Bounds b = in.kids[0];
  if (b.empty) return b;
  if (in.attrs[0] == 0) {
    b.growth /= in.args[0][0].hi;
    return b;
  }
  for (std::size_t a = 0; a < 3; ++a) b.lo[a] = in.args[1][a].lo, b.hi[a] = in.args[2][a].hi;
  b.growth = 1.0;
  return b;
}

// child / factor: the children's bound over the smallest factor; with the box, at least the box
// distance's 1. A factor the placement pass computed as exactly the child's bound gives 1 up to the
// double rounding of the quotient, which is not a factor above 1 (it would mark the node as costing).
double divide_lipschitz(const BoundsInput& in, double children) {
  double l = children / in.args[0][0].lo;
  if (l > 1.0 && l < 1.0 + 1e-12) l = 1.0;
  return in.attrs[0] != 0 ? std::max(l, 1.0) : l;
}

}  // namespace

SDFC_KIND(Divide, "divide", 46);
template <> NodeKind define_kind<KindId::Divide>() {
  NodeKind k{KindId::Divide, "divide", Category::DistanceOffset,
             "divides the child's value by factor (the compiler writes it above each part whose Lipschitz factor is above 1)",
             "child(p) / factor; outside the child's box, at least the distance to it", Exactness::Bound,
             "a bound when factor is at least the child's Lipschitz bound; exact where the box is nearer than the child",
             {flt("factor", Range{1.0, 1e6}, "what the child's value is divided by: at least 1"), child()}};
  // Lowering gives "lo" and "hi" as zeros and "box" 0; passes/local_factors.cpp sets the child's box.
  k.ir_args = {"factor", "lo", "hi"};
  k.ir_args_set = true;
  k.ir_attrs = {"box"};
  k.lipschitz_rule = divide_lipschitz;
  k.lipschitz_doc = "children's / factor (at least 1 with the box)";
  k.bounds = divide_bounds;
  k.bounds_doc = "its own box, growth 1; without one, the child's box, growth the child's / factor";
  k.tolerance = divide_tolerance;
  k.placement = FactorPlacement::PassesThrough;  // a positive scaling of the value, the zero set kept
  k.cpu = cpu_body<DivideBody>(Form::Map);
  k.glsl = glsl_emit(emit_divide);
  return k;
}

}  // namespace sdfc
