#pragma once
// Bounds: a conservative axis-aligned box per shape node, and the interval arithmetic it is built
// from. Each kind's rule (NodeKind::bounds) lives with the kind in the catalogue; passes/bounds.cpp
// applies the rules over the IR, and passes/culling.cpp turns them into the culling the generated
// code and the evaluator do. The contract every rule keeps (spec/nodes.md, "Bounds"):
//
//     for every point p outside `box`:  value(p) >= growth * distance(p, box)
//
// so the node's surface and inside lie within the box, and a union can skip a child whose box is
// farther than the best distance so far. `growth` is 1 for exact distances; a bound that grows more
// slowly than the distance (the ellipsoid's) states how slowly. An axis with an infinite side is
// unbounded there (planes, infinite repetition, params without a range).
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace sdfc {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The values a number can take: [lo, hi], possibly infinite.
struct Interval {
  double lo = -kInf, hi = kInf;
  static Interval point(double v) { return {v, v}; }
  bool is_point() const { return lo == hi; }
  double abs_max() const { return std::max(std::fabs(lo), std::fabs(hi)); }
};

struct Bounds {
  std::array<double, 3> lo{-kInf, -kInf, -kInf}, hi{kInf, kInf, kInf};
  double growth = 1.0;  // in (0, 1]: value(p) >= growth * distance(p, box) outside the box
  bool empty = false;   // nowhere: the value is kFarDistance everywhere (instances of no positions)

  static Bounds unbounded() { return {}; }
  static Bounds nowhere() {
    Bounds b;
    b.lo = {kInf, kInf, kInf};
    b.hi = {-kInf, -kInf, -kInf};
    b.empty = true;
    return b;
  }
  static Bounds centred(double x, double y, double z) { return {{-x, -y, -z}, {x, y, z}, 1.0, false}; }
  bool bounded(int axis) const { return std::isfinite(lo[axis]) && std::isfinite(hi[axis]); }
  bool bounded_any() const { return !empty && (bounded(0) || bounded(1) || bounded(2)); }
  // At least one finite side (a half-space below a floor has one): something to test or clip by.
  bool any_side() const {
    if (empty) return false;
    for (int a = 0; a < 3; ++a)
      if (std::isfinite(lo[a]) || std::isfinite(hi[a])) return true;
    return false;
  }
  bool bounded_all() const { return !empty && bounded(0) && bounded(1) && bounded(2); }
  // Euclidean distance from p to the box (0 inside; infinite axes contribute nothing).
  double distance(const std::array<double, 3>& p) const;
  // The box grown by r on every side (infinite sides stay infinite).
  Bounds inflated(double r) const;
};

// The smallest box containing both (growth: the smaller).
Bounds hull(const Bounds& a, const Bounds& b);

// What a kind's bounds rule sees: its args as intervals per component (float: 1, vec3: 3, mat3: 9
// column-major, vec3 array: 3, the hull of its positions, plus `array_count`), whether each arg is a
// compile-time constant, its attrs, and its children's bounds.
struct BoundsInput {
  std::vector<std::vector<Interval>> args;
  std::vector<bool> arg_const;
  std::vector<std::int32_t> attrs;
  std::vector<Bounds> kids;
  std::size_t array_count = 0;  // instances: the number of positions (their maximum for a param)
  bool array_empty = false;     // instances: a constant array of no positions
};
using BoundsRule = Bounds (*)(const BoundsInput&);

// How far below the smallest child a smooth blend of n children can go (the left fold's reach):
// quadratic min(k, (n-1) k/4), cubic min(k, (n-1) k/6), exponential k log2(n) (its fold is the
// n-ary log-sum-exp). k_max is the largest blend radius the node can have.
double smooth_reach(int kernel, double k_max, std::size_t n);

// The building blocks of the kinds' bounds rules (each kind's rule is in its kind file), and the
// rules several kinds share.
namespace bounds_rules {
double hi_of(const BoundsInput& in, std::size_t arg, std::size_t comp = 0);    // an arg's largest value
double size_of(const BoundsInput& in, std::size_t arg, std::size_t comp = 0);  // the same, at least 0
Bounds shifted(const Bounds& b, const std::vector<Interval>& offset);           // moved over the offset's range
Bounds scaled(const Bounds& c, const std::array<Interval, 3>& factor);         // scaled by both ends per axis
Bounds smallest(const std::vector<Bounds>& kids);                              // the smallest box
Bounds sphere(const BoundsInput&);           // [-r, r]^3, r the first arg
Bounds box(const BoundsInput&);              // [-half_size, half_size], the first arg
Bounds torus(const BoundsInput&);            // xz: major + minor; y: minor
Bounds capped_cylinder(const BoundsInput&);  // xz: radius; y: half_height
}  // namespace bounds_rules

}  // namespace sdfc
