// Lipschitz honesty: sampled gradient norms of every node kind never exceed the bound the compiler
// claims for it (passes/lipschitz.cpp).
#include <catch2/catch.hpp>

#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

// The largest exact (dual-number) gradient norm over the points, per shape node of the module.
double max_gradient_norm(const Module& m, const std::vector<glm::dvec3>& pts) {
  Evaluator<Dual<double>> e(m);
  double worst = 0;
  for (const auto& p : pts) worst = std::max(worst, glm::length(gradient_at(e, p).gradient));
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

TEST_CASE("the examples report a Lipschitz bound of 1 and honour it") {
  for (const auto& path : example_paths()) {
    Module m = optimize(lower_scene(scene_from(read_text(path))));
    CHECK(scene_lipschitz(m) == 1.0);
    CHECK(max_gradient_norm(m, random_points(4, 3000, 6.0)) <= 1.0 + 1e-9);
  }
}

TEST_CASE("the full shader steps by distance / Lipschitz bound") {
  // Every kind today has factor 1, so the step is the distance itself, with no division to pay for.
  CompileOptions o;
  o.full_shader = true;
  auto out = compile_scene(scene_from(R"({"version": 1, "root": {"op": "sphere", "radius": 1}})"), o, "t.json");
  CHECK(out.glsl.find("t += d;") != std::string::npos);
}
