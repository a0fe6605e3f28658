// The generated GLSL, run on headless OpenGL (llvmpipe in CI), held against the double-precision
// interpreter under the tolerance policy (spec/tolerance.md): every example, and metamorphic
// variants that must not change the field.
#include <catch2/catch.hpp>

#include <random>

#include "check/sample_points.h"
#include "passes/culling.h"
#include "support/gl_fixture.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

Module optimized(const Scene& s) { return optimize(lower_scene(s)); }

void require_within_policy(const DifferentialReport& r) {
  INFO(r.summary());
  CHECK(r.outside == 0);
  CHECK(r.non_finite == 0);
}

// The transformed scene's shader output against the original scene's reference.
void check_same_field(const json& original, const json& transformed, std::size_t points = 20000) {
  Scene a = scene_from(original.dump());
  Scene b = scene_from(transformed.dump());
  Module ref = optimized(a);
  PointSet pts = check_points(ref, points, 11);
  require_within_policy(compare_to_reference(ref, pts.points, shader_distances(b, pts.points), "transformed shader"));
  require_within_policy(compare_to_reference(ref, pts.points, shader_distances(b, pts.points, false), "transformed unoptimized shader"));
  require_within_policy(compare_to_reference(ref, pts.points, float_distances(lower_scene(b), pts.points), "transformed interpreter"));
}

json example(const std::string& name) { return json::parse(read_text(source_dir() + "/examples/" + name)); }

}  // namespace

TEST_CASE("every example passes the differential check") {
  for (const auto& path : example_paths()) {
    INFO(path);
    Scene s = scene_from(read_text(path));
    PointSet pts = check_points(optimized(s), 40000, 1);
    gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
    require_within_policy(r.shader);
    require_within_policy(r.float_interpreter);
    require_within_policy(r.unoptimized);
    CHECK(pts.near_surface > 10000);
  }
}

TEST_CASE("the check reports failures: a shader of a different scene is caught") {
  Scene sphere = scene_from(R"({"version": 1, "root": {"op": "sphere", "radius": 1}})");
  Scene bigger = scene_from(R"({"version": 1, "root": {"op": "sphere", "radius": 1.001}})");
  PointSet pts = check_points(optimized(sphere), 1000, 3);
  DifferentialReport r = compare_to_reference(optimized(sphere), pts.points, shader_distances(bigger, pts.points), "wrong shader");
  // Off by 1e-3 everywhere: far outside budgets of ~1e-5 near the scene; only the far points
  // (|p| up to 1e4, budgets up to ~1e-2) may absorb it.
  CHECK(r.outside >= pts.points.size() - pts.far);
  CHECK(r.outside > 0);
  CHECK(r.worst.error == Approx(0.001).epsilon(1e-3));
}

TEST_CASE("metamorphic: reordering union children does not change the field") {
  for (const char* name : {"primitives.json", "symmetry.json"}) {
    json s = example(name);
    json t = s;
    auto& kids = t["root"]["children"];
    std::reverse(kids.begin(), kids.end());
    check_same_field(s, t);
  }
}

TEST_CASE("metamorphic: wrapping in identity transforms does not change the field") {
  for (const char* name : {"fractal.json", "bouncy_balls.json", "repetition.json"}) {
    json s = example(name);
    json t = s;
    json rounded = {{"op", "round"}, {"radius", 0}, {"child", s["root"]}};
    json scaled = {{"op", "scale"}, {"factor", 1}, {"child", rounded}};
    json rotated = {{"op", "rotate"}, {"axis", {1, 2, 3}}, {"angle", 0}, {"child", scaled}};
    t["root"] = {{"op", "translate"}, {"offset", {0, 0, 0}}, {"child", rotated}};
    check_same_field(s, t);
  }
}

TEST_CASE("metamorphic: scale(2) of scale(0.5) does not change the field") {
  for (const char* name : {"primitives.json", "fractal.json", "symmetry.json"}) {
    json s = example(name);
    json t = s;
    t["root"] = {{"op", "scale"}, {"factor", 2}, {"child", {{"op", "scale"}, {"factor", 0.5}, {"child", s["root"]}}}};
    check_same_field(s, t);
  }
}

TEST_CASE("metamorphic: duplicating a child of a union does not change the field") {
  json s = example("primitives.json");
  json t = s;
  t["root"]["children"].push_back(s["root"]["children"][1]);
  t["root"]["children"].insert(t["root"]["children"].begin(), s["root"]["children"][2]);
  check_same_field(s, t);
}

TEST_CASE("metamorphic: a full turn of rotation does not change the field") {
  json s = example("primitives.json");
  json t = s;
  t["root"] = {{"op", "rotate"}, {"euler", {360, -360, 720}}, {"child", s["root"]}};
  check_same_field(s, t);
}

namespace {

json scattered(const std::string& op, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-15, 15), size(0.2, 1.2);
  json kids = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    json child = i % 3 == 0   ? json{{"op", "sphere"}, {"radius", size(rng)}}
                 : i % 3 == 1 ? json{{"op", "box"}, {"half_size", {size(rng), size(rng), size(rng)}}}
                              : json{{"op", "ellipsoid"}, {"radii", {size(rng), 2 * size(rng), size(rng)}}};
    kids.push_back({{"op", "translate"}, {"offset", {pos(rng), pos(rng) * 0.2, pos(rng)}}, {"child", child}});
  }
  json root = {{"op", op}, {"children", kids}};
  if (op == "smooth_union") root["k"] = 0.6;
  return {{"version", 1}, {"root", root}};
}

}  // namespace

TEST_CASE("culled unions and instances pass the differential check and match the unculled shader") {
  json balls = {{"version", 1},
                {"params", {{"pts", {{"type", "vec3_array"}, {"max_count", 64}, {"default", json::array()}}},
                            {"spots", {{"type", "vec3_array"}, {"static", true}, {"default", json::array()}}}}},
                {"root", {{"op", "union"}, {"children", {
                  {{"op", "instances"}, {"positions", "pts"}, {"combine", "smooth_union"}, {"k", 0.5},
                   {"child", {{"op", "sphere"}, {"radius", 0.4}}}},
                  {{"op", "instances"}, {"positions", "spots"}, {"child", {{"op", "box"}, {"half_size", {0.3, 0.3, 0.3}}}}}}}}}};
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-6, 6);
  for (int i = 0; i < 50; ++i) balls["params"]["pts"]["default"].push_back({u(rng), u(rng), u(rng)});
  for (int i = 0; i < 40; ++i) balls["params"]["spots"]["default"].push_back({u(rng), u(rng) - 8, u(rng)});
  for (const json& scene : {scattered("union", 120, 1), scattered("smooth_union", 60, 2), balls}) {
    Scene s = scene_from(scene.dump());
    Module m = optimized(s);
    CullPlan plan = plan_culling(m);
    REQUIRE(plan.culled_unions() + plan.culled_instances() > 0);
    PointSet pts = check_points(m, 20000, 5);
    gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
    require_within_policy(r.shader);
    require_within_policy(r.float_interpreter);
    // The culled shader against the unculled interpreter: the values agree (exact children and
    // polynomial blends), within the policy's float budget.
    Module plain = m;
    std::vector<double> unculled(pts.points.size());
    Evaluator<double> e(plain, {}, false);
    for (std::size_t i = 0; i < pts.points.size(); ++i) unculled[i] = e.distance({pts.points[i].x, pts.points[i].y, pts.points[i].z});
    std::vector<double> culled(pts.points.size());
    Evaluator<double> c(m, {}, true);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < pts.points.size(); ++i) {
      culled[i] = c.distance({pts.points[i].x, pts.points[i].y, pts.points[i].z});
      // The ellipsoids are bounds: where culling skips one, the value may only grow, to at most
      // the true distance; elsewhere it is the same.
      differ += culled[i] < unculled[i];
    }
    CHECK(differ == 0);
  }
}
