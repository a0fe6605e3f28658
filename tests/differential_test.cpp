// The generated GLSL, run on headless OpenGL (llvmpipe in CI), held against the double-precision
// interpreter under the tolerance policy (spec/tolerance.md): every example, and metamorphic
// variants that must not change the field.
#include <catch2/catch.hpp>

#include "check/sample_points.h"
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
