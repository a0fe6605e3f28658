#pragma once
// Forward-mode dual numbers with three partials: evaluating the field on Dual<double> gives the
// distance and its exact gradient (the normal) in one pass. Comparisons look at the value only, so
// min/max/branches pick the same side as the plain evaluation does.
#include <cmath>

#include "math/by_value.h"

namespace sdfc {

template <typename S>
struct Dual {
  S v = 0;
  S d[3] = {0, 0, 0};
  Dual() = default;
  Dual(S value) : v(value) {}  // NOLINT: constants lift implicitly, with zero derivative
  Dual(S value, S dx, S dy, S dz) : v(value), d{dx, dy, dz} {}
  explicit operator S() const { return v; }
};

template <typename S> Dual<S> operator+(Dual<S> a, Dual<S> b) { return {a.v + b.v, a.d[0] + b.d[0], a.d[1] + b.d[1], a.d[2] + b.d[2]}; }
template <typename S> Dual<S> operator-(Dual<S> a, Dual<S> b) { return {a.v - b.v, a.d[0] - b.d[0], a.d[1] - b.d[1], a.d[2] - b.d[2]}; }
template <typename S> Dual<S> operator-(Dual<S> a) { return {-a.v, -a.d[0], -a.d[1], -a.d[2]}; }
template <typename S> Dual<S> operator*(Dual<S> a, Dual<S> b) {
  return {a.v * b.v, a.d[0] * b.v + a.v * b.d[0], a.d[1] * b.v + a.v * b.d[1], a.d[2] * b.v + a.v * b.d[2]};
}
template <typename S> Dual<S> operator/(Dual<S> a, Dual<S> b) {
  S inv = S(1) / b.v;
  S q = a.v * inv;
  return {q, (a.d[0] - q * b.d[0]) * inv, (a.d[1] - q * b.d[1]) * inv, (a.d[2] - q * b.d[2]) * inv};
}
template <typename S> inline constexpr bool kComparesByValue<Dual<S>> = true;  // math/by_value.h

template <typename T> struct ScalarOf { using type = T; };
template <typename S> struct ScalarOf<Dual<S>> { using type = S; };

template <typename S> Dual<S> scale_d(Dual<S> a, S value, S factor) {
  return {value, a.d[0] * factor, a.d[1] * factor, a.d[2] * factor};
}

}  // namespace sdfc
