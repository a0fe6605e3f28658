#pragma once
// A distance that carries the colour of the surface it measures: evaluating the field on
// Coloured<S> gives each point's colour by the very code that gives its distance (every kind, every
// fold, culling included), the way Dual<S> gives the gradient. Comparisons look at the distance, so
// min/max pick the side the plain evaluation picks and take its colour (spec/nodes.md, "Colour");
// the smooth blends mix their sides' colours by the blend's weight (cpu::smin below); a color node
// paints (cpu::paint).
//
// Beside the colour, what the differential check needs to hold another evaluator's colour to it:
//  - margin: how far (in distance units at the root) the distances a colour was decided by could
//    move before the colour changes: |a - b| at each min or max whose sides differ in colour, and at
//    each blend whose sides differ, the change that moves its weight by kBlendColourStep / |colour
//    difference|. An evaluator whose distances are within margin / 2 of these picks the same sides.
//  - slack: what the blends' weights may then add to the colour's error (kBlendColourStep each).
#include <algorithm>
#include <cmath>
#include <limits>

#include "catalogue/catalogue.h"
#include "eval/dual.h"

namespace sdfc {

// The colour error a blend's weight may add in the differential check (about one 8-bit step).
inline constexpr double kBlendColourStep = 1.0 / 256.0;

template <typename S>
struct Coloured {
  S v = 0;
  S c[3] = {S(kDefaultColour[0]), S(kDefaultColour[1]), S(kDefaultColour[2])};
  bool painted = false;  // the colour came from a color node (else it is the default)
  S margin = std::numeric_limits<S>::infinity();
  S slack = 0;
  Coloured() = default;
  Coloured(S value) : v(value) {}  // NOLINT: constants lift implicitly, unpainted
  explicit operator S() const { return v; }
  bool same_colour(const Coloured& o) const { return c[0] == o.c[0] && c[1] == o.c[1] && c[2] == o.c[2]; }
};

namespace coloured_detail {
// Arithmetic keeps the colour of the painted operand (a's when both are): a child's distance
// combined with numbers (scale's d * s, round's d - r) is still the child's surface.
template <typename S> Coloured<S> carry(const Coloured<S>& a, const Coloured<S>& b, S value) {
  Coloured<S> r = a.painted || !b.painted ? a : b;
  r.v = value;
  return r;
}
// Scaling a distance scales the distances its colour was decided by.
template <typename S> Coloured<S> scaled(Coloured<S> r, S factor) {
  if (std::isfinite(r.margin)) r.margin *= std::fabs(factor);
  return r;
}
}  // namespace coloured_detail

template <typename S> Coloured<S> operator+(Coloured<S> a, Coloured<S> b) { return coloured_detail::carry(a, b, a.v + b.v); }
template <typename S> Coloured<S> operator-(Coloured<S> a, Coloured<S> b) { return coloured_detail::carry(a, b, a.v - b.v); }
template <typename S> Coloured<S> operator-(Coloured<S> a) {
  a.v = -a.v;
  return a;
}
template <typename S> Coloured<S> operator*(Coloured<S> a, Coloured<S> b) {
  Coloured<S> r = coloured_detail::carry(a, b, a.v * b.v);
  return a.painted && b.painted ? r : coloured_detail::scaled(r, a.painted ? b.v : a.v);
}
template <typename S> Coloured<S> operator/(Coloured<S> a, Coloured<S> b) {
  Coloured<S> r = coloured_detail::carry(a, b, a.v / b.v);
  return a.painted && !b.painted ? coloured_detail::scaled(r, S(1) / b.v) : r;
}
template <typename S> Coloured<S>& operator+=(Coloured<S>& a, Coloured<S> b) { return a = a + b; }
template <typename S> Coloured<S>& operator-=(Coloured<S>& a, Coloured<S> b) { return a = a - b; }
template <typename S> Coloured<S>& operator*=(Coloured<S>& a, Coloured<S> b) { return a = a * b; }
template <typename S> Coloured<S>& operator/=(Coloured<S>& a, Coloured<S> b) { return a = a / b; }
template <typename S> bool operator<(Coloured<S> a, Coloured<S> b) { return a.v < b.v; }
template <typename S> bool operator>(Coloured<S> a, Coloured<S> b) { return a.v > b.v; }
template <typename S> bool operator<=(Coloured<S> a, Coloured<S> b) { return a.v <= b.v; }
template <typename S> bool operator>=(Coloured<S> a, Coloured<S> b) { return a.v >= b.v; }
template <typename S> bool operator==(Coloured<S> a, Coloured<S> b) { return a.v == b.v; }

template <typename S> struct ScalarOf<Coloured<S>> { using type = S; };
template <typename T> inline constexpr bool is_coloured = false;
template <typename S> inline constexpr bool is_coloured<Coloured<S>> = true;

}  // namespace sdfc
