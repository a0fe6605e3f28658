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

#include "math/dual.h"

namespace sdfc {

// Colour (spec/nodes.md, "Colour"): the albedo of every surface no `color` reaches, the lit shading's
// grey of scenes without colour, and what the other side of a blend mixes with.
inline constexpr double kDefaultColour[3] = {0.8, 0.8, 0.8};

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
// Whether a value carries a surface's colour: painted, or decided between surfaces (a finite
// margin). Plain numbers (the point, constants) do not.
template <typename S> bool carries(const Coloured<S>& x) { return x.painted || std::isfinite(x.margin); }
// Arithmetic keeps the colour of the operand that carries one (a's when both do): a child's
// distance combined with numbers (scale's d * s, round's d - r) is still the child's surface.
template <typename S> Coloured<S> carry(const Coloured<S>& a, const Coloured<S>& b, S value) {
  Coloured<S> r = carries(a) || !carries(b) ? a : b;
  r.v = value;
  r.margin = std::min(a.margin, b.margin);
  return r;
}
}  // namespace coloured_detail

template <typename S> Coloured<S> operator+(Coloured<S> a, Coloured<S> b) { return coloured_detail::carry(a, b, a.v + b.v); }
template <typename S> Coloured<S> operator-(Coloured<S> a, Coloured<S> b) { return coloured_detail::carry(a, b, a.v - b.v); }
template <typename S> Coloured<S> operator-(Coloured<S> a) {
  a.v = -a.v;
  return a;
}
// Scaling a distance by a number scales the distances its colour was decided by.
template <typename S> Coloured<S> operator*(Coloured<S> a, Coloured<S> b) {
  Coloured<S> r = coloured_detail::carry(a, b, a.v * b.v);
  const bool fa = std::isfinite(a.margin), fb = std::isfinite(b.margin);
  if (fa != fb) r.margin = fa ? a.margin * std::fabs(b.v) : b.margin * std::fabs(a.v);
  return r;
}
template <typename S> Coloured<S> operator/(Coloured<S> a, Coloured<S> b) {
  Coloured<S> r = coloured_detail::carry(a, b, a.v / b.v);
  if (std::isfinite(a.margin) && !std::isfinite(b.margin)) r.margin = a.margin / std::fabs(b.v);
  return r;
}
template <typename S> inline constexpr bool kComparesByValue<Coloured<S>> = true;  // math/by_value.h

template <typename S> struct ScalarOf<Coloured<S>> { using type = S; };
template <typename T> inline constexpr bool is_coloured = false;
template <typename S> inline constexpr bool is_coloured<Coloured<S>> = true;

}  // namespace sdfc
