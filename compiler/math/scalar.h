#pragma once
// The scalar functions the CPU kinds use, for float, double and Dual. GLSL's definitions where C's
// differ: min(x, y) = y < x ? y : x, max(x, y) = x < y ? y : x, mod(x, y) = x - y*floor(x/y).
#include <cmath>

#include "math/colour.h"
#include "math/dual.h"

namespace sdfc::cpu {

// A literal in the evaluator's precision: T(lit<T>(0.25)) rounds once, to float for float and Dual<float>.
template <typename T> T lit(double v) { return T(static_cast<typename ScalarOf<T>::type>(v)); }

template <typename T> T min_(T a, T b) { return b < a ? b : a; }
template <typename T> T max_(T a, T b) { return a < b ? b : a; }
template <typename T> T clamp_(T x, T lo, T hi) { return min_(max_(x, lo), hi); }

inline float sqrt_(float x) { return std::sqrt(x); }
inline double sqrt_(double x) { return std::sqrt(x); }
inline float abs_(float x) { return std::fabs(x); }
inline double abs_(double x) { return std::fabs(x); }
inline float floor_(float x) { return std::floor(x); }
inline double floor_(double x) { return std::floor(x); }
inline float exp2_(float x) { return std::exp2(x); }
inline double exp2_(double x) { return std::exp2(x); }
inline float sin_(float x) { return std::sin(x); }
inline double sin_(double x) { return std::sin(x); }
inline float cos_(float x) { return std::cos(x); }
inline double cos_(double x) { return std::cos(x); }
inline float log2_(float x) { return std::log2(x); }
inline double log2_(double x) { return std::log2(x); }

// At 0 the derivative of sqrt is infinite; 0 is taken instead (the subgradient of length() at the
// origin), so a gradient at a primitive's centre is zero rather than NaN.
template <typename S> Dual<S> sqrt_(Dual<S> a) {
  S r = std::sqrt(a.v);
  return scale_d(a, r, r > S(0) ? S(0.5) / r : S(0));
}
template <typename S> Dual<S> abs_(Dual<S> a) { return a.v < S(0) ? -a : a; }
template <typename S> Dual<S> floor_(Dual<S> a) { return Dual<S>(std::floor(a.v)); }
template <typename S> Dual<S> exp2_(Dual<S> a) {
  S e = std::exp2(a.v);
  return scale_d(a, e, e * S(0.69314718055994531));
}
template <typename S> Dual<S> sin_(Dual<S> a) { return scale_d(a, std::sin(a.v), std::cos(a.v)); }
template <typename S> Dual<S> cos_(Dual<S> a) { return scale_d(a, std::cos(a.v), -std::sin(a.v)); }
template <typename S> Dual<S> log2_(Dual<S> a) { return scale_d(a, std::log2(a.v), S(1.4426950408889634) / a.v); }

// On Coloured: the functions of one distance keep its colour; min and max take the colour of the
// side they pick and, where the sides' colours differ, narrow the margin to the gap between them
// (eval/colour.h).
template <typename S> Coloured<S> with_value(Coloured<S> a, S v) {
  a.v = v;
  return a;
}
template <typename S> Coloured<S> sqrt_(Coloured<S> a) { return with_value(a, std::sqrt(a.v)); }
template <typename S> Coloured<S> abs_(Coloured<S> a) { return with_value(a, std::fabs(a.v)); }
template <typename S> Coloured<S> floor_(Coloured<S> a) { return with_value(a, std::floor(a.v)); }
template <typename S> Coloured<S> exp2_(Coloured<S> a) { return with_value(a, std::exp2(a.v)); }
template <typename S> Coloured<S> sin_(Coloured<S> a) { return with_value(a, std::sin(a.v)); }
template <typename S> Coloured<S> cos_(Coloured<S> a) { return with_value(a, std::cos(a.v)); }
template <typename S> Coloured<S> log2_(Coloured<S> a) { return with_value(a, std::log2(a.v)); }
// Sides of one colour: either may be picked, so the colour's margin and slack are both sides'
// (a blend's saturated weight gives exactly a painted colour, with the blend's slack).
template <typename S> Coloured<S> picked(Coloured<S> chosen, const Coloured<S>& a, const Coloured<S>& b) {
  if (a.same_colour(b)) {
    chosen.margin = std::min(a.margin, b.margin);
    chosen.slack = std::max(a.slack, b.slack);
  } else {
    chosen.margin = std::min(chosen.margin, S(std::fabs(a.v - b.v)));
  }
  return chosen;
}
template <typename S> Coloured<S> min_(Coloured<S> a, Coloured<S> b) { return picked(b < a ? b : a, a, b); }
template <typename S> Coloured<S> max_(Coloured<S> a, Coloured<S> b) { return picked(a < b ? b : a, a, b); }

template <typename T> T mod_(T x, T y) { return x - y * floor_(x / y); }

}  // namespace sdfc::cpu
