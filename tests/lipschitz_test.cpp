// Lipschitz honesty: the gradient norms of every node kind, at sampled points and at the largest a
// local ascent finds from the largest of them, never exceed the bound the compiler claims for it
// (passes/lipschitz.cpp). Each factor's own worst case, derived, is in tests/rules_worst_case_test.cpp.
#include <catch2/catch.hpp>

#include <algorithm>

#include "check/random_scene.h"
#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

// The largest exact (dual-number) gradient norm over the points and over a local ascent from the
// largest four of them (steps from 1/20 of the points' extent down to 1e-6 of it). The ascent is on
// the gradient norm, the limit of |f(p) - f(q)| / |p - q|, and not on that ratio itself: a repeated
// field jumps at its cells' borders, which the factor does not cover (spec/nodes.md), and the
// gradient on either side is still held to it.
double max_gradient_norm(const Module& m, const std::vector<glm::dvec3>& pts) {
  Evaluator<Dual<double>> e(m);
  auto norm = [&](const glm::dvec3& p) { return glm::length(gradient_at(e, p).gradient); };
  std::vector<std::pair<double, glm::dvec3>> seen;
  double extent = 0;
  for (const auto& p : pts) {
    seen.push_back({norm(p), p});
    extent = std::max({extent, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  }
  const std::size_t starts = std::min<std::size_t>(4, seen.size());
  std::partial_sort(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(starts), seen.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  double worst = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    worst = std::max(worst, seen[i].first);
    if (i < starts) worst = std::max(worst, norm(ascend(norm, seen[i].second, extent / 20, extent * 1e-6, 300)));
  }
  return worst;
}

}  // namespace

TEST_CASE("every node kind's sampled gradient norm is within its claimed Lipschitz bound") {
  for (const auto& kind : catalogue()) {
    for (int v = 0; v < variant_count(kind); ++v) {
      Module m = optimize(lower_scene(scene_from(sample_scene(kind, v).dump())));
      double bound = scene_lipschitz(m);
      double seen = max_gradient_norm(m, random_points(static_cast<std::uint32_t>(v + 1), 4000, 3.0));
      INFO(kind.op << " variant " << v << ": claimed " << bound << ", sampled " << seen);
      // 1e-9 relative: the dual-number gradient is exact up to double rounding.
      CHECK(seen <= bound * (1 + 1e-9));
      CHECK(seen > 0.1);  // the sampling actually reached the field
    }
  }
}

TEST_CASE("ellipsoids of any aspect ratio are 1-Lipschitz") {
  // Quilez's k0*(k0-1)/k1 bound reaches gradient norms of 28 at 1:10 and is unbounded near the
  // centre; the bound sdfc uses, (|p/r| - 1) * min(r), never exceeds 1.
  for (const char* radii : {"[1, 2, 1]", "[0.05, 1, 3]", "[10, 0.1, 1]", "[1, 1, 100]"}) {
    Module m = optimize(lower_scene(scene_from(std::string(R"({"version": 1, "root": {"op": "ellipsoid", "radii": )") + radii + "}}")));
    double seen = max_gradient_norm(m, random_points(3, 20000, 5.0));
    INFO(radii << ": " << seen);
    CHECK(seen <= 1.0 + 1e-9);
    CHECK(scene_lipschitz(m) == 1.0);
  }
}

TEST_CASE("the examples report their Lipschitz bounds and honour them") {
  // As written, 1 for every example but the one of the deformations, whose twist (up to 120 degrees
  // per unit within radius 0.75) has the largest factor: 1 + (2 pi / 3) 0.75, + 1. As lowered, 1 for
  // all: each deformed part is under the root's union and divided there (passes/local_factors.cpp).
  for (const auto& path : example_paths()) {
    INFO(path);
    const Scene s = scene_from(read_text(path));
    const bool deformed = path.find("deformations.json") != std::string::npos;
    Module written = optimize(lower_graph(s));
    CHECK(scene_lipschitz(written) == Approx(deformed ? 2.0 + 2.0 * 3.14159265358979 / 3.0 * 0.75 : 1.0).epsilon(1e-12));
    Module m = optimize(lower_scene(s));
    CHECK(scene_lipschitz(m) == 1.0);
    CHECK(max_gradient_norm(m, random_points(4, 3000, 6.0)) <= scene_lipschitz(m) * (1 + 1e-9));
    if (deformed) CHECK(max_gradient_norm(written, random_points(4, 3000, 6.0)) > 1.05);  // the written field needed its factor
  }
}

TEST_CASE("the full shader steps by distance / Lipschitz bound") {
  // A factor of 1 (every kind but the deformations) steps the distance itself, with no division to
  // pay for; a stretch of 4 at the root (a prism stretched unequally across its section does not
  // fold, and nothing above it divides) steps d / 4.
  CompileOptions o;
  o.full_shader = true;
  auto out = compile_scene(scene_from(R"({"version": 1, "root": {"op": "sphere", "radius": 1}})"), o, "t.json");
  CHECK(out.glsl.find("t += d;") != std::string::npos);
  auto stretched = compile_scene(scene_from(R"({"version": 1, "root": {"op": "stretch", "factor": [4, 1, 2],
      "child": {"op": "tri_prism", "radius": 1, "half_height": 1}}})"), o, "t.json");
  CHECK(stretched.glsl.find("t += d * 0.25;") != std::string::npos);
}

TEST_CASE("deformations have factors above 1 from their fields and params and their gradients reach past 1") {
  // The sampling test above holds every kind to its bound; here the bound is above 1 and the
  // field's gradients actually exceed 1 (so a bound of 1 would be wrong), for literal fields and for
  // params, whose whole range counts.
  struct Case {
    const char* json;
    double bound;
  };
  const Case cases[] = {
      {R"({"version": 1, "root": {"op": "stretch", "factor": [3, 1, 0.5], "child": {"op": "sphere", "radius": 1}}})", 6.0},
      {R"({"version": 1, "params": {"s": {"type": "float", "default": 2, "min": 0.5, "max": 2}},
          "root": {"op": "stretch", "factor": [{"param": "s"}, 1, 1], "child": {"op": "box", "half_size": 0.5}}})", 4.0},
      {R"({"version": 1, "root": {"op": "displace", "amplitude": 0.2, "frequency": 6, "child": {"op": "sphere", "radius": 1}}})", 2.2},
      {R"({"version": 1, "params": {"a": {"type": "float", "default": 0.1, "min": -0.3, "max": 0.2}},
          "root": {"op": "displace", "amplitude": {"param": "a"}, "frequency": 4,
                   "child": {"op": "stretch", "factor": [2, 1, 1], "child": {"op": "sphere", "radius": 1}}}})", 2.0 + 1.2},
      // A box twisted by 90 degrees per unit within radius 1.2: k = pi / 2, 1 + k 1.2 + 1.
      {R"({"version": 1, "root": {"op": "twist", "rate": 90, "radius": 1.2,
          "child": {"op": "box", "half_size": [0.8, 1.5, 0.3]}}})", 2.0 + 3.14159265358979 / 2 * 1.2},
      // A bar bent by 30 degrees per unit (a param up to 45) within radius 2.5.
      {R"({"version": 1, "params": {"r": {"type": "float", "default": 30, "min": -45, "max": 30}},
          "root": {"op": "bend", "rate": {"param": "r"}, "radius": 2.5,
                   "child": {"op": "box", "half_size": [2, 0.2, 0.3]}}})", 2.0 + 3.14159265358979 / 4 * 2.5},
  };
  for (const auto& c : cases) {
    // The graph as written: lowering would fold the stretched spheres and boxes (local_factors_test).
    Module m = optimize(lower_graph(scene_from(c.json)));
    double seen = max_gradient_norm(m, random_points(8, 20000, 3.0));
    INFO(c.json << ": claimed " << scene_lipschitz(m) << ", sampled " << seen);
    CHECK(scene_lipschitz(m) == Approx(c.bound).epsilon(1e-12));
    CHECK(seen <= scene_lipschitz(m) * (1 + 1e-9));
    CHECK(seen > 1.05);
  }
}

TEST_CASE("random graphs' gradient norms are within their claimed Lipschitz bounds") {
  // The generator's graphs nest the deformations inside one another and inside every other kind,
  // where a factor that composes wrongly would show; the ascent climbs from the largest norms.
  // Both as written and as lowered (with its divides: passes/local_factors.cpp, whose factors the
  // rules compose the same way).
  std::size_t above_one = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const Scene s = scene_from(random_scene(seed).dump());
    for (bool lowered : {false, true}) {
      Module m = optimize(lowered ? lower_scene(s) : lower_graph(s));
      double bound = scene_lipschitz(m);
      double seen = max_gradient_norm(m, random_points(static_cast<std::uint32_t>(seed), 400, 4.0));
      INFO("random scene " << seed << (lowered ? " lowered" : " as written") << ": claimed " << bound << ", sampled " << seen << "\n"
                           << print_module(m));
      CHECK(seen <= bound * (1 + 1e-9));  // the dual-number gradient is exact up to double rounding
      if (!lowered) above_one += seen > 1.05;
    }
  }
  CHECK(above_one > 3);  // some graphs do reach past 1 (their deformations' factors count)
}
