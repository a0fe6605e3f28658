// The per-kind bounds rules (catalogue/bounds.h states the contract each keeps). Each rule's comment
// says why its box and growth keep it; tests/bounds_test.cpp samples every kind and random graphs.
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
namespace {

double hi_of(const BoundsInput& in, std::size_t arg, std::size_t comp = 0) { return in.args[arg][comp].hi; }

// A non-negative size that may be a param: its largest value (infinite when the param has no max).
double size_of(const BoundsInput& in, std::size_t arg, std::size_t comp = 0) { return std::max(0.0, hi_of(in, arg, comp)); }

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

}  // namespace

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
// The hull of both end points, grown by the radius.
Bounds capsule(const BoundsInput& in) {
  Bounds b;
  double r = size_of(in, 2);
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::min(in.args[0][a].lo, in.args[1][a].lo) - r;
    b.hi[a] = std::max(in.args[0][a].hi, in.args[1][a].hi) + r;
  }
  return b;
}
Bounds capped_cylinder(const BoundsInput& in) {
  double h = size_of(in, 0), r = size_of(in, 1);
  return Bounds::centred(r, h, r);
}
Bounds capped_cone(const BoundsInput& in) {
  double h = size_of(in, 0), r = std::max(size_of(in, 1), size_of(in, 2));
  return Bounds::centred(r, h, r);
}
// A half-space is bounded on one side of one axis when its normal is a constant axis direction
// (dot(p, +-e) - offset is then exactly the distance to the solid); any other plane is unbounded.
Bounds plane(const BoundsInput& in) {
  Bounds b;
  if (!in.arg_const[0]) return b;
  int axis = -1, zeros = 0;
  for (int a = 0; a < 3; ++a) {
    if (in.args[0][a].lo == 0) ++zeros;
    else axis = a;
  }
  if (zeros != 2) return b;
  double sign = in.args[0][axis].lo;  // +-1 after normalization
  if (sign > 0) b.hi[axis] = in.args[1][0].hi;   // solid where p.axis <= offset
  else b.lo[axis] = -in.args[1][0].hi;           // solid where -p.axis <= offset
  return b;
}
// (|p/r| - 1) * min(r) grows more slowly than the distance to [-r, r]: with q = p / r, the distance
// to the box is at most max(r) times the distance from q to the unit cube, which is at most
// |q| - 1 (the cube contains the unit ball). So value >= min(r) / max(r) * distance.
Bounds ellipsoid(const BoundsInput& in) {
  Bounds b = Bounds::centred(size_of(in, 0, 0), size_of(in, 0, 1), size_of(in, 0, 2));
  double smallest = std::min({in.args[0][0].lo, in.args[0][1].lo, in.args[0][2].lo});
  double largest = std::max({b.hi[0], b.hi[1], b.hi[2]});
  b.growth = smallest > 0 && std::isfinite(largest) ? std::min(1.0, smallest / largest) : 0.0;
  if (!(b.growth > 0)) return Bounds::unbounded();
  return b;
}
Bounds octahedron(const BoundsInput& in) {
  double s = size_of(in, 0);
  return Bounds::centred(s, s, s);
}

// Prisms along y: the regular polygon's circumradius (apothem / cos(pi / n), rounded up) in x and z.
Bounds hex_prism(const BoundsInput& in) {
  double r = 1.1547006 * size_of(in, 0), h = size_of(in, 1);
  return Bounds::centred(r, h, r);
}
Bounds octagon_prism(const BoundsInput& in) {
  double r = 1.0823923 * size_of(in, 0), h = size_of(in, 1);
  return Bounds::centred(r, h, r);
}
// The triangular prism's value is the largest of its five planes' distances (a bound). Outside the
// prism it is at least 0.44 times the distance to it: the worst direction leaves a corner where two
// sides (normals 120 degrees apart) meet a cap, u = cos(a) m + sin(a) y with m the sides' unit
// mean, where the largest plane value max(cos(a) / 2, sin(a)) is least, 1 / sqrt(5) = 0.447.
Bounds tri_prism(const BoundsInput& in) {
  double r = size_of(in, 0), h = size_of(in, 1);
  Bounds b = Bounds::centred(r, h, r);
  b.growth = 0.44;
  return b;
}
// The link: two half rings of radius major joined by straight sides of length 2 half_length, in xy.
Bounds link(const BoundsInput& in) {
  double le = size_of(in, 0), r1 = size_of(in, 1), r2 = size_of(in, 2);
  return Bounds::centred(r1 + r2, le + r1 + r2, r2);
}
// The hull of its two balls: bottom_radius at y = -half_height, top_radius at y = +half_height.
// Either ball may reach past the other's far side (a top ball larger than 2 half_height plus the
// bottom one's radius: found by the random graphs), so both ends take the farther ball. Sizes from
// params: each end takes its extreme over the params' ranges (the smallest half height included).
Bounds round_cone(const BoundsInput& in) {
  double r1 = size_of(in, 0), r2 = size_of(in, 1), r = std::max(r1, r2);
  double h_hi = size_of(in, 2), h_lo = std::max(0.0, in.args[2][0].lo);
  Bounds b = Bounds::centred(r, 0, r);
  b.lo[1] = std::min(-h_hi - r1, h_lo - r2);
  b.hi[1] = std::max(h_hi + r2, -h_lo + r1);
  return b;
}
// A spherical shell of radius r, thickness t: within the ball of radius r + t.
Bounds cut_hollow_sphere(const BoundsInput& in) {
  double r = size_of(in, 0) + size_of(in, 2);
  return Bounds::centred(r, r, r);
}
// Base [-half_base, half_base]^2 at y = -height / 2, apex at y = +height / 2.
Bounds pyramid(const BoundsInput& in) {
  double b = size_of(in, 0), h = 0.5 * size_of(in, 1);
  return Bounds::centred(b, h, b);
}
// Half diagonals along x and z, half height along y, grown by the edge radius in x and z.
Bounds rhombus(const BoundsInput& in) {
  double r = size_of(in, 3);
  return Bounds::centred(size_of(in, 0) + r, size_of(in, 2), size_of(in, 1) + r);
}
// Unbounded along its axis (y).
Bounds infinite_cylinder(const BoundsInput& in) {
  double r = size_of(in, 0);
  Bounds b = Bounds::centred(r, 0, r);
  b.lo[1] = -kInf;
  b.hi[1] = kInf;
  return b;
}
// The hull of its corners, grown by the thickness.
Bounds triangle(const BoundsInput& in) {
  Bounds b;
  double t = size_of(in, 3);
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::min({in.args[0][a].lo, in.args[1][a].lo, in.args[2][a].lo}) - t;
    b.hi[a] = std::max({in.args[0][a].hi, in.args[1][a].hi, in.args[2][a].hi}) + t;
  }
  return b;
}

// min of the children >= min over children of growth_i * distance to box_i >= growth * distance to
// the hull.
Bounds union_(const BoundsInput& in) {
  Bounds b = in.kids[0];
  for (const auto& k : in.kids) b = hull(b, k);
  return b;
}
// max(a, b, ...) >= each child's value, so any one child's box holds.
Bounds intersection(const BoundsInput& in) { return smallest(in.kids); }
// max(a, -b, ...) >= a; the smooth subtraction -smin(-a, b) >= max(a, -b) >= a too.
Bounds subtraction(const BoundsInput& in) { return in.kids[0]; }
// smin folds stay within smooth_reach of the smallest child, so the union's box grown by
// reach / growth holds (growth * distance - reach = growth * (distance - reach / growth)). The smooth
// intersection is at least the max (smin <= min), so it takes the intersection's rule.
Bounds smooth_union(const BoundsInput& in) {
  Bounds u = union_(in);
  double reach = smooth_reach(in.attrs[0], in.args[0][0].hi, in.kids.size());
  if (reach == 0) return u;
  if (!std::isfinite(reach) || u.empty) return std::isfinite(reach) ? u : Bounds::unbounded();
  return u.inflated(reach / u.growth);
}

Bounds translate(const BoundsInput& in) { return shifted(in.kids[0], in.args[0]); }
// The same field as the child's.
Bounds child(const BoundsInput& in) { return in.kids[0]; }
// child(M p) with M orthonormal: the node's box holds the child's box turned by M^T. A constant M
// turns the eight corners; a param-driven rotation can turn the box any way about the origin, so the
// box becomes the cube around the ball through its farthest corner.
Bounds rotate(const BoundsInput& in) {
  const Bounds& c = in.kids[0];
  if (c.empty) return c;
  if (!c.bounded_all()) return Bounds::unbounded();
  Bounds b;
  b.growth = c.growth;
  if (in.arg_const[0]) {
    b.lo = {kInf, kInf, kInf};
    b.hi = {-kInf, -kInf, -kInf};
    for (int corner = 0; corner < 8; ++corner) {
      double q[3];
      for (int a = 0; a < 3; ++a) q[a] = (corner >> a) & 1 ? c.hi[a] : c.lo[a];
      for (int row = 0; row < 3; ++row) {
        // (M^T q)[row] = sum over a of M[a][row] q[a]; column-major: M[a][row] is element row * 3 + a.
        double v = 0;
        for (int a = 0; a < 3; ++a) v += in.args[0][static_cast<std::size_t>(row * 3 + a)].lo * q[a];
        b.lo[row] = std::min(b.lo[row], v);
        b.hi[row] = std::max(b.hi[row], v);
      }
    }
    // The turned corners were computed in double: a few ulps of room.
    return b.inflated(1e-12 * (1 + std::max({c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]})));
  }
  double r = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double s = 0;
    for (int a = 0; a < 3; ++a) {
      double v = (corner >> a) & 1 ? c.hi[a] : c.lo[a];
      s += v * v;
    }
    r = std::max(r, std::sqrt(s));
  }
  b.lo = {-r, -r, -r};
  b.hi = {r, r, r};
  return b;
}
// s * child(p / s) >= s * growth * distance(p / s, box) = growth * distance(p, s box), for every s in
// the factor's range (positive): the hull of the box scaled by both ends.
Bounds scale(const BoundsInput& in) { return scaled(in.kids[0], {in.args[0][0], in.args[0][0], in.args[0][0]}); }
// max(s) child(p / s) >= max(s) growth distance(p / s, box) >= growth distance(p, s box): the child's
// box scaled per axis (both ends of each factor's range), growth unchanged.
Bounds stretch(const BoundsInput& in) { return scaled(in.kids[0], {in.args[0][0], in.args[0][1], in.args[0][2]}); }
// twist and bend keep the distance from their axis and the coordinate along it, so a child whose box
// lies within the cylinder of its corners' radius R_c keeps to that cylinder: for points within
// `radius` the turned point is as far from the cylinder as the point; past `radius` the value is
// the pulled-in point's plus the pull, and growth <= 1 (triangle inequality). The box is the square
// around the cylinder, the axis's range the child's. A child reaching past `radius` (or unbounded
// across the axis) gets an unbounded plane: the value there depends on the child inside.
namespace {
Bounds turn_bounds(const BoundsInput& in, int a, int b, int axis) {
  const Bounds& c = in.kids[0];
  if (c.empty) return c;
  Bounds out = Bounds::unbounded();
  out.growth = c.growth;
  out.lo[axis] = c.lo[axis];
  out.hi[axis] = c.hi[axis];
  const double ra = std::max(std::fabs(c.lo[a]), std::fabs(c.hi[a])), rb = std::max(std::fabs(c.lo[b]), std::fabs(c.hi[b]));
  const double rc = std::sqrt(ra * ra + rb * rb);
  const double radius = in.args[1][0].lo;  // the smallest radius the param can take
  if (std::isfinite(rc) && rc <= radius) {
    out.lo[a] = out.lo[b] = -rc;
    out.hi[a] = out.hi[b] = rc;
  }
  return out;
}
}  // namespace
Bounds twist(const BoundsInput& in) { return turn_bounds(in, 0, 2, 1); }
Bounds bend(const BoundsInput& in) { return turn_bounds(in, 0, 1, 2); }
// child + offset with |offset| <= |amplitude|: the box grows by |amplitude| / growth.
Bounds displace(const BoundsInput& in) {
  const Bounds& c = in.kids[0];
  double a = in.args[0][0].abs_max();
  if (a == 0 || c.empty) return c;
  return c.inflated(a / c.growth);
}
// round: child - r; onion: |child| - t, and outside the box the child is positive, so both are the
// child minus a constant: the box grows by r / growth.
Bounds offset(const BoundsInput& in) {
  const Bounds& c = in.kids[0];
  double r = size_of(in, 0);
  if (r == 0 || c.empty) return c;
  return c.inflated(r / c.growth);
}
// p.a = |p.a - o| + o evaluates the child at q.a >= o only, where the distance to the box equals
// the distance to the box clipped to [o, inf) on a, and the node is that clipped box and its mirror
// image. An offset that is a param takes the hull over its range.
Bounds mirror(const BoundsInput& in) {
  Bounds b = in.kids[0];
  if (b.empty) return b;
  for (int a = 0; a < 3; ++a) {
    if (!(in.attrs[0] & (1 << a))) continue;
    const Interval& o = in.args[0][static_cast<std::size_t>(a)];
    if (!std::isfinite(o.lo) || !std::isfinite(o.hi) || !std::isfinite(b.hi[a])) {
      b.lo[a] = -kInf, b.hi[a] = kInf;
      continue;
    }
    double top = std::max(b.hi[a], o.hi);  // the clipped box's top, for the largest offset
    b.lo[a] = 2 * o.lo - std::max(b.hi[a], o.lo);  // its mirror image's bottom, for the smallest
    b.hi[a] = top;
  }
  return b;
}
// Repeated axes (any period above 0 in the range) are unbounded; the others keep the child's box.
Bounds repeat(const BoundsInput& in) {
  Bounds b = in.kids[0];
  if (b.empty) return b;
  for (int a = 0; a < 3; ++a)
    if (in.args[0][static_cast<std::size_t>(a)].hi > 0) b.lo[a] = -kInf, b.hi[a] = kInf;
  return b;
}
// The child at the cell centres s * (i - (n - 1) / 2): the box widens by s (n - 1) / 2 on each side.
Bounds repeat_finite(const BoundsInput& in) {
  Bounds b = in.kids[0];
  if (b.empty) return b;
  for (int a = 0; a < 3; ++a) {
    double s = std::max(0.0, in.args[0][static_cast<std::size_t>(a)].hi);
    double n = in.args[1][static_cast<std::size_t>(a)].hi;
    double w = s * (n - 1) / 2;
    if (std::isnan(w)) w = kInf;
    b.lo[a] -= w, b.hi[a] += w;
  }
  return b;
}
// The child moved to every position (the hull of the positions), a union or a smooth union of
// array_count copies.
Bounds instances(const BoundsInput& in) {
  if (in.array_empty) return Bounds::nowhere();
  Bounds b = shifted(in.kids[0], in.args[0]);
  if (in.attrs[0] != 1 || b.empty) return b;
  double reach = smooth_reach(in.attrs[1], in.args[1][0].hi, in.array_count);
  if (!std::isfinite(reach)) return Bounds::unbounded();
  return reach > 0 ? b.inflated(reach / b.growth) : b;
}

}  // namespace bounds_rules
}  // namespace sdfc
