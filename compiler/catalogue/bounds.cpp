// Bounds and the building blocks of the kinds' bounds rules (catalogue/bounds.h states the contract
// each rule keeps; each kind's rule is in its kind file, with a comment that says why its box and
// growth keep it; tests/bounds_test.cpp samples every kind and random graphs). The rules here are
// the ones several kinds share.
#include <algorithm>

#include "catalogue/bounds.h"
#include "catalogue/catalogue.h"

namespace sdfc {

double Bounds::distance(const std::array<double, 3>& p) const {
  if (empty) return kInf;
  double s = 0;
  for (int a = 0; a < 3; ++a) {
    double out = std::max({lo[a] - p[a], p[a] - hi[a], 0.0});
    s += out * out;
  }
  return std::sqrt(s);
}

Bounds Bounds::inflated(double r) const {
  if (empty) return *this;
  Bounds b = *this;
  for (int a = 0; a < 3; ++a) b.lo[a] -= r, b.hi[a] += r;
  return b;
}

Bounds hull(const Bounds& a, const Bounds& b) {
  if (a.empty) return b;
  if (b.empty) return a;
  Bounds h;
  for (int i = 0; i < 3; ++i) h.lo[i] = std::min(a.lo[i], b.lo[i]), h.hi[i] = std::max(a.hi[i], b.hi[i]);
  h.growth = std::min(a.growth, b.growth);
  return h;
}

double smooth_reach(int kernel, double k_max, std::size_t n) {
  if (!(k_max > 0) || n < 2) return 0;
  double pairs = static_cast<double>(n - 1);
  switch (static_cast<Kernel>(kernel)) {
    case Kernel::Quadratic: return std::min(k_max, pairs * k_max / 4);
    case Kernel::Cubic: return std::min(k_max, pairs * k_max / 6);
    case Kernel::Exponential: return k_max * std::log2(static_cast<double>(n));
  }
  return kInf;
}

namespace bounds_rules {

double hi_of(const BoundsInput& in, std::size_t arg, std::size_t comp) { return in.args[arg][comp].hi; }

// A non-negative size that may be a param: its largest value (infinite when the param has no max).
double size_of(const BoundsInput& in, std::size_t arg, std::size_t comp) { return std::max(0.0, hi_of(in, arg, comp)); }

// The box of `b` moved by every offset in the intervals.
Bounds shifted(const Bounds& b, const std::vector<Interval>& offset) {
  if (b.empty) return b;
  Bounds r = b;
  for (int a = 0; a < 3; ++a) r.lo[a] += offset[a].lo, r.hi[a] += offset[a].hi;
  return r;
}

// The box `c` scaled per axis by every factor in the intervals (positive factors: both ends).
Bounds scaled(const Bounds& c, const std::array<Interval, 3>& factor) {
  if (c.empty) return c;
  Bounds b = c;
  for (int a = 0; a < 3; ++a) {
    double s0 = factor[a].lo, s1 = factor[a].hi;
    b.lo[a] = std::min(c.lo[a] * s0, c.lo[a] * s1);
    b.hi[a] = std::max(c.hi[a] * s0, c.hi[a] * s1);
    if (std::isnan(b.lo[a])) b.lo[a] = -kInf;
    if (std::isnan(b.hi[a])) b.hi[a] = kInf;
  }
  return b;
}

// The one child's box whose rule of "value >= that child's value" holds (intersection, subtraction):
// the smallest, as the intersection of boxes is not a valid box (two crossed bars are near each
// other's ends, far from their crossing, and max(a, b) is small there).
Bounds smallest(const std::vector<Bounds>& kids) {
  const Bounds* best = &kids[0];
  auto volume = [](const Bounds& b) {
    if (b.empty) return -1.0;
    double v = 1;
    for (int a = 0; a < 3; ++a) v *= b.hi[a] - b.lo[a];
    return std::isnan(v) ? kInf : v;
  };
  for (const auto& k : kids)
    if (volume(k) < volume(*best)) best = &k;
  return *best;
}

// Exact distances whose surface lies in the box: the distance to the surface is at least the
// distance to the box. Sizes from params take their maximum.
Bounds sphere(const BoundsInput& in) {
  double r = size_of(in, 0);
  return Bounds::centred(r, r, r);
}
// box: [-b, b]; round_box too (its half_size includes the rounding, and outside [-b, b] its value is
// length(max(|p| - b + r, 0)) - r >= |max(|p| - b, 0)| for any r >= 0).
Bounds box(const BoundsInput& in) { return Bounds::centred(size_of(in, 0, 0), size_of(in, 0, 1), size_of(in, 0, 2)); }
Bounds torus(const BoundsInput& in) {
  double R = size_of(in, 0), r = size_of(in, 1);
  return Bounds::centred(R + r, r, R + r);
}
Bounds capped_cylinder(const BoundsInput& in) {
  double h = size_of(in, 0), r = size_of(in, 1);
  return Bounds::centred(r, h, r);
}

}  // namespace bounds_rules
}  // namespace sdfc
