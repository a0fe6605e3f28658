#pragma once
// The points a differential check probes: where fields are easy (random points) and where they are
// hard (the origin, symmetry planes, repetition cell borders, near the surface, far away).
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "ir/ir.h"

namespace sdfc {

struct PointSet {
  std::vector<glm::dvec3> points;  // every coordinate is exactly a float: the shader sees the same point
  std::size_t origin_and_axes = 0, random = 0, planes = 0, cell_borders = 0, near_surface = 0, far = 0;
};

// `count` points (at least 64), deterministic for a seed on every platform.
PointSet check_points(const Module& m, std::size_t count, std::uint64_t seed);

// A deterministic generator independent of the standard library's distributions.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed * 0x9e3779b97f4a7c15ull + 1) {}
  std::uint64_t next();
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(unit() * static_cast<double>(n)) % n; }

 private:
  std::uint64_t state_;
};

}  // namespace sdfc
