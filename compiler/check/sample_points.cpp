#include "check/sample_points.h"

#include <algorithm>
#include <cmath>

#include "check/tolerance.h"
#include "eval/eval.h"

namespace sdfc {

std::uint64_t Rng::next() {
  // splitmix64: small, fast, and the same sequence everywhere.
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

PointSet check_points(const Module& m, std::size_t count, std::uint64_t seed) {
  count = std::max<std::size_t>(count, 64);
  Rng rng(seed);
  PointSet out;
  auto& pts = out.points;
  // The extent to probe: the scene's constants set its size; at least 2, at most 100 units.
  double extent = std::clamp(2.0 + 1.5 * tolerance_policy(m).scene_scale, 2.0, 100.0);
  auto random_point = [&](double r) { return glm::dvec3(rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r)); };

  for (double a : {0.0, 1.0, -1.0, 0.5 * extent}) {
    pts.push_back({a, 0, 0});
    pts.push_back({0, a, 0});
    pts.push_back({0, 0, a});
  }
  out.origin_and_axes = pts.size();

  // Planes where folds act: mirror offsets and the coordinate planes.
  std::vector<std::pair<int, double>> planes = {{0, 0.0}, {1, 0.0}, {2, 0.0}};
  std::vector<std::pair<int, double>> borders;
  // A fold's period or offset may be a uniform: probe where its default puts the planes.
  const std::vector<std::vector<double>> values = value_defaults(m);
  auto known = [&](NodeId v) -> const std::vector<double>* { return &values[v]; };
  for (const Node& n : m.nodes()) {
    if (!n.is_shape) continue;
    if (n.kind() == KindId::Mirror && known(n.args[0])) {
      for (int a = 0; a < 3; ++a)
        if (n.attrs[attr::kAxes] & (1 << a)) planes.push_back({a, (*known(n.args[0]))[static_cast<std::size_t>(a)]});
    }
    if ((n.kind() == KindId::Repeat || n.kind() == KindId::RepeatFinite) && known(n.args[0])) {
      for (int a = 0; a < 3; ++a) {
        double c = (*known(n.args[0]))[static_cast<std::size_t>(a)];
        if (c > 0)
          for (int k = -3; k <= 3; ++k) borders.push_back({a, (k + 0.5) * c});  // cell borders of a centred repeat
      }
    }
  }

  std::size_t n_random = count * 35 / 100, n_planes = count / 10, n_borders = borders.empty() ? 0 : count / 10;
  std::size_t n_far = count / 20;
  for (std::size_t i = 0; i < n_random; ++i) pts.push_back(random_point(extent));
  out.random = n_random;
  // `n` random points, each moved onto one of `where` (an axis and its coordinate) drawn at random:
  // the fold planes, then the cell borders, in that order (the differential tests' points depend on
  // the order in which the generator is drawn).
  auto points_on = [&](const std::vector<std::pair<int, double>>& where, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      glm::dvec3 p = random_point(extent);
      auto [axis, at] = where[rng.below(where.size())];
      p[axis] = at;
      pts.push_back(p);
    }
    return n;
  };
  out.planes = points_on(planes, n_planes);
  out.cell_borders = points_on(borders, n_borders);
  for (std::size_t i = 0; i < n_far; ++i) {
    // Far points, out to 1e4: the documented valid range is |p| <= 1e4 (spec/tolerance.md).
    glm::dvec3 dir = random_point(1.0);
    double len = glm::length(dir);
    if (len < 1e-3) dir = {1, 0, 0}, len = 1;
    pts.push_back(dir / len * std::pow(10.0, rng.uniform(2.0, 4.0)));
  }
  out.far = n_far;

  // Near the surface: Newton steps along the exact gradient from random points, then a nudge of at
  // most 1e-3 so the points straddle the surface. The points step together, one batched dual-number
  // walk per step (a walk per point and step was most of a fuzz input's time); each point stops at
  // the first step whose gradient or distance is unusable, as it would alone.
  Evaluator<Dual<double>> grad(m);
  using D = Dual<double>;
  std::size_t remaining = count > pts.size() ? count - pts.size() : 0;
  std::vector<glm::dvec3> starts(remaining), nudges(remaining);
  for (std::size_t i = 0; i < remaining; ++i) {
    starts[i] = random_point(extent);
    nudges[i] = random_point(1e-3);
  }
  std::vector<bool> stepping(remaining, true);
  std::vector<cpu::V3<D>> seeded(remaining);
  std::vector<D> distance(remaining);
  for (int step = 0; step < 4; ++step) {
    for (std::size_t i = 0; i < remaining; ++i) {
      const glm::dvec3& p = starts[i];
      seeded[i] = {D(p.x, 1, 0, 0), D(p.y, 0, 1, 0), D(p.z, 0, 0, 1)};
    }
    grad.distances(seeded.data(), remaining, distance.data());
    for (std::size_t i = 0; i < remaining; ++i) {
      if (!stepping[i]) continue;
      const D& d = distance[i];
      glm::dvec3 g(d.d[0], d.d[1], d.d[2]);
      double gg = glm::dot(g, g);
      if (!(gg > 1e-12) || !std::isfinite(d.v) || std::fabs(d.v) > 1e6) {
        stepping[i] = false;
        continue;
      }
      starts[i] -= g * (d.v / gg);
    }
  }
  for (std::size_t i = 0; i < remaining; ++i) pts.push_back(starts[i] + nudges[i]);
  out.near_surface = remaining;
  for (auto& p : pts) p = float_point(p);  // check/tolerance.h: GCC 12.2 dropped the rounding of x and y
  return out;
}

}  // namespace sdfc
