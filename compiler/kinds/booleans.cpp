// The booleans and the smooth blends: folds of their children, left to right. A union or smooth
// union the culling plan covers is written by the backends' culled walk (eval/eval.cpp,
// glsl/culled_union.cpp), which folds with the same combine.
#include <algorithm>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using namespace cpu;

namespace {

const char* const kSmoothNote = "a bound (never overestimates) inside the blend region of width k; exact outside it";

struct UnionBody {
  template <typename T> static auto combine(const Args<T>&) {
    return [](T d, T di) { return min_(d, di); };
  }
};
struct IntersectionBody {
  template <typename T> static auto combine(const Args<T>&) {
    return [](T d, T di) { return max_(d, di); };
  }
};
struct SubtractionBody {
  template <typename T> static auto combine(const Args<T>&) {
    return [](T d, T di) { return max_(d, -di); };
  }
};
struct SmoothUnionBody {
  template <typename T> static auto combine(const Args<T>& a) {
    return [k = a.f("k"), kernel = int(a.attr("kernel"))](T d, T di) { return smin(kernel, d, di, k); };
  }
};
struct SmoothIntersectionBody {
  template <typename T> static auto combine(const Args<T>& a) {
    return [k = a.f("k"), kernel = int(a.attr("kernel"))](T d, T di) { return -smin(kernel, -d, -di, k); };
  }
};
struct SmoothSubtractionBody {
  template <typename T> static auto combine(const Args<T>& a) {
    return [k = a.f("k"), kernel = int(a.attr("kernel"))](T d, T di) { return -smin(kernel, -d, di, k); };
  }
};

enum class Hard { Union, Intersection, Subtraction };

// min and max as GLSL folds them; with colour, the colour of the child that decides: min and max
// as GLSL defines them (min(a, b) is b < a ? b : a), each step a branch that takes the distance and
// the colour together.
Task<std::string> emit_hard(KindEmitter& w, std::string p, Hard op) {
  if (w.culled()) co_return co_await w.culled_fold(p);
  std::vector<std::string> ds, cs;
  for (std::size_t i = 0; i < w.child_count(); ++i) {
    ds.push_back(co_await w.child(i, p));
    cs.push_back(w.colour());
  }
  w.set_colour(cs[0]);
  if (w.colour_mode() && std::any_of(cs.begin(), cs.end(), [&](const std::string& c) { return c != cs[0]; })) {
    std::string acc = w.dist(ds[0]), col = w.colour_var(cs[0]);
    for (std::size_t i = 1; i < ds.size(); ++i) {
      const std::string v = op == Hard::Subtraction ? "-" + ds[i] : ds[i];
      const std::string wins = op == Hard::Union ? v + " < " + acc : acc + " < " + v;
      w.statement("if (" + wins + ") { " + acc + " = " + v + "; " + col + " = " + cs[i] + "; }");
    }
    w.set_colour(col);
    co_return acc;
  }
  std::string acc = ds[0];
  for (std::size_t i = 1; i < ds.size(); ++i) {
    if (op == Hard::Union) acc = "min(" + acc + ", " + ds[i] + ")";
    else if (op == Hard::Intersection) acc = "max(" + acc + ", " + ds[i] + ")";
    else acc = "max(" + acc + ", -" + ds[i] + ")";
    // Long n-ary folds are split into one statement per step, to keep lines and nesting short.
    if (i + 1 < ds.size() && i % 8 == 0) acc = w.dist(acc);
  }
  co_return ds.size() == 1 ? ds[0] : w.dist(acc);
}
Task<std::string> emit_union(KindEmitter& w, std::string p) { co_return co_await emit_hard(w, p, Hard::Union); }
Task<std::string> emit_intersection(KindEmitter& w, std::string p) { co_return co_await emit_hard(w, p, Hard::Intersection); }
Task<std::string> emit_subtraction(KindEmitter& w, std::string p) { co_return co_await emit_hard(w, p, Hard::Subtraction); }

// The colour function's blend of colours `ca` (side a) and `cb` by a's weight in smin(a, b, k): a
// new colour variable, written before the blend's own distance.
std::string blended_colour(KindEmitter& w, int kernel, const std::string& a, const std::string& b, const std::string& k,
                           const std::string& ca, const std::string& cb) {
  const char* weight = smin_weight_helper(kernel);
  w.use_helper(weight);
  return w.colour_var("mix(" + cb + ", " + ca + ", " + weight + "(" + a + ", " + b + ", " + k + "))");
}

// smin folded over the children; intersection and subtraction through negation (-smin(-a, -b)
// and -smin(-a, b)).
Task<std::string> emit_smooth(KindEmitter& w, std::string p, Hard op) {
  if (w.culled()) co_return co_await w.culled_fold(p);
  const int kernel = w.attr("kernel");
  const char* smin_name = smin_helper(kernel);
  w.use_helper(smin_name);
  std::string k = w.arg("k");
  std::string acc = co_await w.child(0, p);
  std::string col = w.colour();
  for (std::size_t i = 1; i < w.child_count(); ++i) {
    std::string di = co_await w.child(i, p);
    if (w.colour_mode() && w.colour() != col) {
      // a is the fold so far (negated for the intersection and subtraction, as below), b the child.
      const bool negate_b = op == Hard::Intersection;
      const bool negate_a = op != Hard::Union;
      col = blended_colour(w, kernel, (negate_a ? "-" : "") + acc, (negate_b ? "-" : "") + di, k, col, w.colour());
    }
    std::string f = std::string(smin_name) + "(";
    if (op == Hard::Union) acc = w.dist(f + acc + ", " + di + ", " + k + ")");
    else if (op == Hard::Intersection) acc = w.dist("-" + f + "-" + acc + ", -" + di + ", " + k + ")");
    else acc = w.dist("-" + f + "-" + acc + ", " + di + ", " + k + ")");
  }
  w.set_colour(col);
  co_return acc;
}
Task<std::string> emit_smooth_union(KindEmitter& w, std::string p) { co_return co_await emit_smooth(w, p, Hard::Union); }
Task<std::string> emit_smooth_intersection(KindEmitter& w, std::string p) { co_return co_await emit_smooth(w, p, Hard::Intersection); }
Task<std::string> emit_smooth_subtraction(KindEmitter& w, std::string p) { co_return co_await emit_smooth(w, p, Hard::Subtraction); }

// min of the children >= min over children of growth_i * distance to box_i >= growth * distance to
// the hull.
Bounds union_bounds(const BoundsInput& in) {
  Bounds b = in.kids[0];
  for (const auto& k : in.kids) b = hull(b, k);
  return b;
}
// max(a, b, ...) >= each child's value, so any one child's box holds.
Bounds intersection_bounds(const BoundsInput& in) { return bounds_rules::smallest(in.kids); }
// max(a, -b, ...) >= a; the smooth subtraction -smin(-a, b) >= max(a, -b) >= a too.
Bounds subtraction_bounds(const BoundsInput& in) { return in.kids[0]; }
// smin folds stay within smooth_reach of the smallest child, so the union's box grown by
// reach / growth holds (growth * distance - reach = growth * (distance - reach / growth)). The smooth
// intersection is at least the max (smin <= min), so it takes the intersection's rule.
Bounds smooth_union_bounds(const BoundsInput& in) {
  Bounds u = union_bounds(in);
  double reach = smooth_reach(in.attrs[0], in.args[0][0].hi, in.kids.size());
  if (reach == 0) return u;
  if (!std::isfinite(reach) || u.empty) return std::isfinite(reach) ? u : Bounds::unbounded();
  return u.inflated(reach / u.growth);
}

NodeKind fold_kind(NodeKind k, BoundsRule bounds, const char* bounds_doc, CpuBody cpu, GlslEmit emit) {
  k.bounds = bounds;
  k.bounds_doc = bounds_doc;
  k.tolerance = tolerance_keeps_point;
  k.cpu = std::move(cpu);
  k.glsl = glsl_emit(emit);
  if (k.category == Category::SmoothBlend) k.ir_attrs = {"kernel"};
  // min and max of the children: each child's sign and zero set are all the result's depend on, so
  // each may be divided by its own factor (the blends read their children's values: they keep it).
  if (k.category == Category::Boolean) k.placement = FactorPlacement::DividesEach;
  return k;
}

}  // namespace

SDFC_KIND(Union, "union", 10);
template <> NodeKind define_kind<KindId::Union>() {
  return fold_kind({KindId::Union, "union", Category::Boolean, "everything inside any child", "min(d0, d1, ...)",
                    Exactness::ExactIfChildrenExact, "exact outside the shape; inside, a bound where children overlap", {children(1)}},
                   union_bounds, "the hull of the children's boxes", cpu_body<UnionBody>(Form::Fold), emit_union);
}

SDFC_KIND(Intersection, "intersection", 11);
template <> NodeKind define_kind<KindId::Intersection>() {
  return fold_kind({KindId::Intersection, "intersection", Category::Boolean, "what is inside every child", "max(d0, d1, ...)",
                    Exactness::Bound, "a bound: exact only where one child is nearest", {children(1)}},
                   intersection_bounds, "the smallest child's box", cpu_body<IntersectionBody>(Form::Fold), emit_intersection);
}

SDFC_KIND(Subtraction, "subtraction", 12);
template <> NodeKind define_kind<KindId::Subtraction>() {
  return fold_kind({KindId::Subtraction, "subtraction", Category::Boolean, "the first child minus all the others",
                    "max(d0, -d1, -d2, ...)", Exactness::Bound, "a bound", {children(2)}},
                   subtraction_bounds, "the first child's box", cpu_body<SubtractionBody>(Form::Fold), emit_subtraction);
}

SDFC_KIND(SmoothUnion, "smooth_union", 13);
template <> NodeKind define_kind<KindId::SmoothUnion>() {
  return fold_kind({KindId::SmoothUnion, "smooth_union", Category::SmoothBlend, "union with a rounded seam",
                    "quadratic: h = max(k-|a-b|,0)/k; min(a,b) - h*h*k/4; cubic: min(a,b) - h^3*k/6; "
                    "exponential: m - k*log2(exp2((m-a)/k) + exp2((m-b)/k)), m = min(a,b)",
                    Exactness::Bound, kSmoothNote, {children(1), blend_k(), kernel()}},
                   smooth_union_bounds, "the hull grown by the fold's reach / growth", cpu_body<SmoothUnionBody>(Form::Fold),
                   emit_smooth_union);
}

SDFC_KIND(SmoothIntersection, "smooth_intersection", 14);
template <> NodeKind define_kind<KindId::SmoothIntersection>() {
  return fold_kind({KindId::SmoothIntersection, "smooth_intersection", Category::SmoothBlend, "intersection with a rounded seam",
                    "-smin(-a, -b, k)", Exactness::Bound, kSmoothNote, {children(1), blend_k(), kernel()}},
                   intersection_bounds, "the smallest child's box", cpu_body<SmoothIntersectionBody>(Form::Fold),
                   emit_smooth_intersection);
}

SDFC_KIND(SmoothSubtraction, "smooth_subtraction", 15);
template <> NodeKind define_kind<KindId::SmoothSubtraction>() {
  return fold_kind({KindId::SmoothSubtraction, "smooth_subtraction", Category::SmoothBlend,
                    "the first child minus the others, with a rounded seam", "-smin(-a, b, k)", Exactness::Bound, kSmoothNote,
                    {children(2), blend_k(), kernel()}},
                   subtraction_bounds, "the first child's box", cpu_body<SmoothSubtractionBody>(Form::Fold),
                   emit_smooth_subtraction);
}

}  // namespace sdfc
