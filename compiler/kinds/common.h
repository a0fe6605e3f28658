#pragma once
// The CPU helpers more than one kind file calls (their GLSL twins: kinds/common.cpp), spelled as
// their GLSL twins spell them, operation for operation.
#include <limits>
#include <string>
#include <vector>

#include "catalogue/kind_body.h"

namespace sdfc {
// The GLSL helpers more than one kind calls, in output order (kinds/common.cpp).
const std::vector<HelperSource>& common_glsl_helpers();
// The GLSL helper of a smooth blend's kernel (Kernel: 0 quadratic, 1 cubic, 2 exponential), and of
// its weight (the colour function's mix).
const char* smin_helper(int kernel);
const char* smin_weight_helper(int kernel);
// x clamped to the largest float in GLSL: x itself wherever it is finite (GLSL 4.x has signed
// infinities); the twin of cpu::saturate.
inline std::string glsl_saturated(const std::string& x) { return "clamp(" + x + ", -3.4028235e38, 3.4028235e38)"; }
}  // namespace sdfc

namespace sdfc::cpu {

constexpr double kMinBlend = 1.17549435e-38;  // below this a blend is hard (catalogue.h)

// GLSL's sign(): -1, 0 or 1.
template <typename T> T sign_(T x) { return T(0) < x ? T(1) : x < T(0) ? T(-1) : T(0); }
// -1 below 0, else 1: the side of a boundary, where the distance beside it is 0 anyway (GLSL's
// sign(0) = 0 would zero a distance that is not 0 at a degenerate size).
template <typename T> T side_(T x) { return x < T(0) ? T(-1) : T(1); }
template <typename T> V3<T> cross(V3<T> a, V3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The distance to a segment's points a + t (b - a); a == b: to a (capsule, triangle's edges).
template <typename T> T segment_distance(V3<T> p, V3<T> a, V3<T> b) {
  V3<T> pa = p - a, ba = b - a;
  T dd = dot(ba, ba);
  return sdf_length(pa - ba * (dd > T(0) ? clamp(dot(pa, ba) / dd, T(0), T(1)) : T(0)));
}

// The capped 2D distance of a prism or slab: d.x the section's signed distance, d.y the cap's.
template <typename T> T capped(V2<T> d) { return min_(max_(d.x, d.y), T(0)) + sdf_length(vmax(d, T(0))); }

// k * x, an angle in radians (or a sine's argument) that grows with a coordinate, with x first
// clamped to +-h / max(|k|, 1/2), h half the largest value (float: 1.7e38, about 2^127): rate 3600
// (k = 62.8 per unit) at y = 6e36 made 3.8e38, past the largest float, and sin(inf) is NaN (issue
// 26). The clamp binds only where |k x| would pass h (to the division's rounding; never for
// |k| <= 1/2, whose limit is the largest value, nor in double at a float's coordinates); elsewhere the angle is k * x, bit for bit. Where it binds, a
// float x cannot resolve the phase: one float step of x turns the angle by |k| ulp(x) >= h 2^-24,
// about 2^103 radians, so every angle is the exact field's at a point within float's own spacing
// of x (the tolerance walk allows the twist (1 + |q|) (2^-11 + 8 u (1 + a)) for its turn, far past
// any value there); the turned point, or the sine, is as good as float can make it, and finite.
// As sdfc_turn_angle spells it.
template <typename T> T turn_limit(T k) { return largest<T>() * lit<T>(0.5) / max_(abs_(k), lit<T>(0.5)); }
template <typename T> T turn_angle(T k, T x) {
  T limit = turn_limit(k);
  return k * clamp_(x, -limit, limit);
}

// As the GLSL helpers: branch-free, k below kMinBlend divides by kMinBlend instead (h stays below 1
// and the correction below k, so the blend is the hard minimum up to less than kMinBlend).
template <typename T> T smin_quadratic(T a, T b, T k) {
  T h = max_(k - abs_(a - b), T(0)) / max_(k, lit<T>(kMinBlend));
  return min_(a, b) - h * h * k * lit<T>(0.25);
}

template <typename T> T smin_cubic(T a, T b, T k) {
  T h = max_(k - abs_(a - b), T(0)) / max_(k, lit<T>(kMinBlend));
  return min_(a, b) - h * h * h * k * lit<T>(0.16666666666666666);
}

// Shifted by the minimum so one exponent is exactly 0: no underflow to log2(0) for distant points.
template <typename T> T smin_exponential(T a, T b, T k) {
  if (k < lit<T>(kMinBlend)) return min_(a, b);
  T m = min_(a, b);
  return m - k * log2_(exp2_((m - a) / k) + exp2_((m - b) / k));
}

// On dual numbers the polynomial blends take their derivative from the smooth formula, not from the
// branches min() and abs() pick: where a == b, min(a, b) takes a's derivative while abs(a - b) takes
// the side where a > b (so min should have been b's), and the gradient came out as (3a' - b') / 2
// instead of (a' + b') / 2 (on the seam of two unit spheres, (2, 0, 0) where it is 0). With u =
// |a - b| and h = max(k - u, 0) / k, the value is min(a, b) - c(h) k, and its partials are
//   quadratic (c = h^2 / 4): d/d(larger) = h / 2,   d/d(smaller) = 1 - h / 2,   d/dk = -h (2 - h) / 4
//   cubic     (c = h^3 / 6): d/d(larger) = h^2 / 2, d/d(smaller) = 1 - h^2 / 2, d/dk = -h^2 (3 - 2h) / 6
// and on the seam both children weigh 1/2. The value is the scalar formula's, bit for bit.
// The weight of a in smin(a, b, k): d smin / d a, which is 1 - (d smin / d b) (spec/nodes.md,
// "Colour": the blends mix colours by it). As the GLSL helpers sdfc_smin_weight_*.
template <typename S> S smin_weight(int kernel, S a, S b, S k) {
  if (kernel == 2) {
    if (k < lit<S>(kMinBlend)) return b < a ? S(0) : S(1);
    S m = min_(a, b);
    S ea = exp2_((m - a) / k), eb = exp2_((m - b) / k);
    return ea / (ea + eb);
  }
  S h = max_(k - abs_(a - b), S(0)) / max_(k, lit<S>(kMinBlend));
  S w_larger = kernel == 1 ? h * h * lit<S>(0.5) : h * lit<S>(0.5);
  return a < b ? S(1) - w_larger : b < a ? w_larger : lit<S>(0.5);
}
// A bound on the rate of change of smin_weight with a - b, times k: 1/4 for the exponential (its
// largest is ln 2 / 4), 1/2 for the quadratic, 1 for the cubic (h <= 1).
inline double smin_weight_slope(int kernel) { return kernel == 2 ? 0.25 : kernel == 1 ? 1.0 : 0.5; }

template <typename S> Dual<S> smin_polynomial_dual(bool cubic, Dual<S> a, Dual<S> b, Dual<S> k) {
  S v = cubic ? smin_cubic(a.v, b.v, k.v) : smin_quadratic(a.v, b.v, k.v);
  S h = max_(k.v - abs_(a.v - b.v), S(0)) / max_(k.v, lit<S>(kMinBlend));
  S wa = smin_weight(cubic ? 1 : 0, a.v, b.v, k.v);
  S wb = S(1) - wa;
  S wk = cubic ? -(h * h * (S(3) - S(2) * h)) / S(6) : -(h * (S(2) - h)) / S(4);
  Dual<S> r(v);
  for (int i = 0; i < 3; ++i) r.d[i] = wa * a.d[i] + wb * b.d[i] + wk * k.d[i];
  return r;
}
template <typename S> Dual<S> smin_quadratic(Dual<S> a, Dual<S> b, Dual<S> k) { return smin_polynomial_dual(false, a, b, k); }
template <typename S> Dual<S> smin_cubic(Dual<S> a, Dual<S> b, Dual<S> k) { return smin_polynomial_dual(true, a, b, k); }

template <typename T> T smin(int kernel, T a, T b, T k) {
  switch (kernel) {
    case 1: return smin_cubic(a, b, k);
    case 2: return smin_exponential(a, b, k);
    default: return smin_quadratic(a, b, k);
  }
}

// A blend of two coloured distances: the distance is the plain blend's, the colour the sides' mixed
// by a's weight (as GLSL's mix(b, a, w)). Where the colours differ, the margin is what moves the
// weight by kBlendColourStep / (the largest component difference), and the slack grows by that step.
template <typename S> Coloured<S> smin(int kernel, Coloured<S> a, Coloured<S> b, Coloured<S> k) {
  const S value = smin(kernel, a.v, b.v, k.v);
  if (k.v < lit<S>(kMinBlend)) return with_value(min_(a, b), value);  // the hard operation: min's decision
  Coloured<S> r = b < a ? b : a;
  r.v = value;
  r.painted = a.painted || b.painted;
  r.margin = std::min(a.margin, b.margin);
  r.slack = std::max(a.slack, b.slack);
  if (a.same_colour(b)) return r;
  const S w = smin_weight(kernel, a.v, b.v, k.v);
  S spread = 0;
  for (int i = 0; i < 3; ++i) {
    r.c[i] = b.c[i] * (S(1) - w) + a.c[i] * w;
    spread = std::max(spread, S(std::fabs(a.c[i] - b.c[i])));
  }
  r.margin = std::min(r.margin, S(kBlendColourStep * k.v / (smin_weight_slope(kernel) * spread)));
  r.slack += S(kBlendColourStep);
  return r;
}

// A color node's colour on a coloured distance: painted over whatever the child had, which no
// longer matters (no margin, no slack). A plain distance has no colour to paint.
template <typename T, typename S> void paint(T& d, const S* rgb) {
  if constexpr (is_coloured<T>) {
    for (int i = 0; i < 3; ++i) d.c[i] = static_cast<decltype(d.v)>(rgb[i]);
    d.painted = true;
    d.margin = std::numeric_limits<decltype(d.v)>::infinity();
    d.slack = 0;
  }
}

// The culling test of a union's groups (passes/culling.h), as the GLSL helper sdfc_box_distance and
// the test around it spell it: visit where growth * distance(p, [lo, hi]) <= max(best + reach, 0).
template <typename T> T box_distance(V3<T> p, V3<T> lo, V3<T> hi) {
  V3<T> o(max_(lo.x - p.x, p.x - hi.x), max_(lo.y - p.y, p.y - hi.y), max_(lo.z - p.z, p.z - hi.z));
  return sdf_length(vmax(o, T(0)));
}
template <typename T> bool cull_visits(V3<T> p, V3<T> lo, V3<T> hi, T growth, T best, T reach) {
  return growth * box_distance(p, lo, hi) <= max_(best + reach, T(0));
}

}  // namespace sdfc::cpu
