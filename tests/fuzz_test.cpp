// A few hundred seeded random graphs (every node kind, random parameters, depths and DAG sharing)
// through the full differential check: shader vs interpreter, optimized vs unoptimized, float vs
// double, all under the tolerance policy. A failure prints the shrunk minimal scene.
#include <catch2/catch.hpp>

#include "check/random_scene.h"
#include "support/gl_fixture.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

TEST_CASE("300 random graphs pass the differential check") {
  std::set<std::string> ops;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    gl::FuzzOutcome r = gl::fuzz_graph(gl_context(), seed, 1500, /*shrink=*/true);
    INFO("seed " << seed << ": " << r.failure << "\nminimal scene: " << r.minimal.dump());
    REQUIRE(r.ok);
    std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& j) {
      if (j.is_object() && j.contains("op") && j["op"].is_string()) ops.insert(j["op"].get<std::string>());
      if (j.is_structured())
        for (const auto& v : j) walk(v);
    };
    walk(r.scene);
  }
  // The graphs covered the whole catalogue.
  for (const auto& k : catalogue()) CHECK(ops.count(k.op) == 1);
}

TEST_CASE("regressions found by fuzzing stay fixed") {
  // seed 6: an ellipsoid radius of 1e-30 overflowed p / r to inf in float.
  // seed 164: a plane normal of (0, -1e-30, 0) underflowed to length 0 in float and flipped to +y.
  // seed 53: a capped cone of half height 1.2e-38 and no radii was NaN in float (below).
  for (const char* json : {R"({"version": 1, "root": {"op": "ellipsoid", "radii": [1, 1e-30, 1]}})",
                           R"({"version": 1, "root": {"op": "plane", "normal": [0, -1e-30, 0]}})",
                           // seed 53 (with long lists and arrays): dot(k2, k2) of a point-like cone
                           // underflowed to 0 in float, and 0 / 0 gave NaN at the origin.
                           R"({"version": 1, "root": {"op": "capped_cone", "half_height": 1.2e-38, "bottom_radius": 0, "top_radius": 0}})",
                           R"({"version": 1, "params": {"n": {"type": "vec3", "default": [0, -1e-30, 0]}},
                               "root": {"op": "plane", "normal": {"param": "n"}}})"}) {
    INFO(json);
    Scene s = scene_from(json);
    Module m = optimize(lower_scene(s));
    gl::ShaderCheck r = gl::check_scene(gl_context(), s, random_points(2, 2000, 5.0));
    INFO(r.shader.summary() << "\n" << r.unoptimized.summary());
    CHECK(r.ok());
  }
  // seeds 51 and 201: periods and scale factors near FLT_MIN overflowed |p| / period; now rejected.
  CHECK(has_error(errors_of(R"({"version": 1, "root": {"op": "repeat", "period": [0, 1.2e-38, 0], "child": {"op": "sphere", "radius": 1}}})"),
                  "/root/period/1", "must be 0 or >= 0.001"));
  CHECK(has_error(errors_of(R"({"version": 1, "root": {"op": "scale", "factor": 1.2e-38, "child": {"op": "sphere", "radius": 1}}})"),
                  "/root/factor", "must be >= 0.000001 and <= 1000000"));
  CHECK(has_error(errors_of(R"({"version": 1, "params": {"c": {"type": "float", "default": 1, "min": 0, "max": 2}},
                               "root": {"op": "repeat", "period": {"param": "c"}, "child": {"op": "sphere", "radius": 1}}})"),
                  "/root/period", "can take values outside the range of period"));
  CHECK(has_error(errors_of(R"({"version": 1, "root": {"op": "iterate", "count": 30, "scale": 0.5,
                               "base": {"op": "box", "half_size": 1}, "body": {"op": "sphere", "radius": 1}}})"),
                  "/root/scale", "scale^(count-1) within [1e-6, 1e6]"));
}

TEST_CASE("the budget counts constants times the scale factors above them") {
  // Found by random scenes: nested scale(1e6) makes distances of 1e12; a budget from the largest
  // constant alone (1e6) was 7.6 where float rounding of 1e12 is 65536.
  Scene s = scene_from(R"({"version": 1, "root": {"op": "scale", "factor": 1000000, "child": {"op": "union", "children": [
      {"op": "sphere", "radius": 0}, {"op": "scale", "factor": 1000000, "child": {"op": "sphere", "radius": 1}}]}}})");
  Module m = optimize(lower_scene(s));
  CHECK(tolerance_policy(m).scene_scale == Approx(1e12));
  gl::ShaderCheck r = gl::check_scene(gl_context(), s, random_points(8, 3000, 50.0));
  INFO(r.shader.summary());
  CHECK(r.ok());
}
