// The generated GLSL, run on headless OpenGL (llvmpipe in CI), held against the double-precision
// interpreter under the tolerance policy (spec/tolerance.md): every example, and metamorphic
// variants that must not change the field.
#include <catch2/catch.hpp>

#include <random>

#include "check/random_scene.h"
#include "check/sample_points.h"
#include "passes/culling.h"
#include "support/gl_fixture.h"
#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

Module optimized(const Scene& s) { return optimize(lower_scene(s)); }

void require_within_policy(const DifferentialReport& r) {
  INFO(r.summary());
  CHECK(r.points > 0);  // a shader the renderer could not run compared nothing (ShaderCheck::shader_not_run)
  CHECK(r.enough_compared());  // a check that compared fewer than half of its points has held little
  CHECK(r.outside == 0);
  CHECK(r.non_finite == 0);
}

// The colour reports of a check (empty for a scene without colour): within the tolerance, and most
// points decided (an undecided point is one where float may rightly pick another surface).
void require_colours_within_policy(const gl::ShaderCheck& r) {
  for (const ColourReport* c : {&r.shader_colours, &r.float_colours}) {
    INFO(c->summary());
    CHECK(c->ok());
    CHECK(c->undecided <= c->points / 4);
  }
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
    require_colours_within_policy(r);
    CHECK(r.shader.unresolvable == 0);  // every example is within float's resolution of its cells
    CHECK(pts.near_surface > 10000);
  }
}

TEST_CASE("every sample of every node kind passes the differential check") {
  // The shader, the float interpreter and the unoptimized IR of each kind on its own (catalogue
  // order, every enum and axes variant), at the check's points: the policy a new kind must meet.
  for (const auto& kind : catalogue()) {
    for (int v = 0; v < variant_count(kind); ++v) {
      Scene s = scene_from(sample_scene(kind, v).dump());
      PointSet pts = check_points(optimized(s), 4000, 3);
      gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
      INFO(kind.op << " variant " << v);
      require_within_policy(r.shader);
      require_within_policy(r.float_interpreter);
      require_within_policy(r.unoptimized);
      require_colours_within_policy(r);
    }
  }
}

TEST_CASE("the shader's colours agree with the interpreter's in every rule") {
  // Each rule of spec/nodes.md's "Colour" on the GL path: hard booleans, each kernel's blends (and
  // their intersection and subtraction forms), instances with colours (a uniform array, and a
  // static one long enough to be culled in sceneSDF), a colour param, a union long enough for
  // sceneSDF's culling and tables, and a colour under a repeat (the cells' borders).
  auto ball = [](double x, double z, json colour) {
    return json{{"op", "translate"}, {"offset", {x, 0, z}}, {"child", {{"op", "sphere"}, {"radius", 0.7}}}, {"color", colour}};
  };
  std::vector<json> roots;
  for (std::string op : {"union", "intersection", "subtraction"})
    roots.push_back({{"op", op}, {"children", {ball(-0.4, 0, {1, 0, 0}), ball(0.4, 0, {0, 0, 1}), ball(0, 0.5, {0, 1, 0})}}});
  for (std::string kernel : {"quadratic", "cubic", "exponential"})
    for (std::string op : {"smooth_union", "smooth_intersection", "smooth_subtraction"})
      roots.push_back({{"op", op}, {"k", 0.3}, {"kernel", kernel},
                       {"children", {ball(-0.4, 0, {1, 0, 0}), ball(0.4, 0, {0, 0, 1}), ball(0, 0.5, {0, 1, 0})}}});
  json many = json::array();
  for (int i = 0; i < 40; ++i) many.push_back(ball(i % 8 - 3.5, i / 8 - 2.0, {(i % 5) / 4.0, (i % 3) / 2.0, (i % 7) / 6.0}));
  roots.push_back({{"op", "union"}, {"children", many}});
  roots.push_back({{"op", "repeat"}, {"period", {2, 0, 0}}, {"child", {{"op", "union"}, {"children", {ball(-0.5, 0, {1, 0, 0}), ball(0.5, 0, {0, 0, 1})}}}}});
  roots.push_back({{"op", "sphere"}, {"radius", 1}, {"color", {{"param", "tint"}}}});
  json positions = json::array(), colours = json::array();
  for (int i = 0; i < 48; ++i) {
    positions.push_back({i % 6 - 2.5, (i / 6) % 4 - 1.5, i / 24 - 0.5});
    colours.push_back({(i % 4) / 3.0, (i % 5) / 4.0, (i % 6) / 5.0});
  }
  for (bool uniform : {true, false})
    for (std::string combine : {"union", "smooth_union"})
      roots.push_back({{"op", "instances"}, {"positions", uniform ? "pos" : "static_pos"}, {"colors", "col"}, {"combine", combine}, {"k", 0.4},
                       {"child", {{"op", "sphere"}, {"radius", 0.45}}}});
  const json params = {{"tint", {{"type", "vec3"}, {"default", {0.2, 0.6, 0.9}}, {"min", 0}, {"max", 1}}},
                       {"pos", {{"type", "vec3_array"}, {"default", positions}}},
                       {"static_pos", {{"type", "vec3_array"}, {"default", positions}, {"static", true}}},
                       {"col", {{"type", "vec3_array"}, {"default", colours}, {"static", true}}}};
  for (const json& root : roots) {
    INFO(root.dump());
    json scene = {{"version", 1}, {"params", params}, {"root", root}};
    Scene s = scene_from(scene.dump());
    PointSet pts = check_points(optimized(s), 6000, 5);
    gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
    require_within_policy(r.shader);
    require_colours_within_policy(r);
    CHECK(r.shader_colours.points == pts.points.size());  // the scene has colour: its colours were compared
  }
}

TEST_CASE("the colour check catches a shader that paints another colour") {
  // The scene's own shader against the reference of the same scene with one colour changed by
  // 0.01, far above the 1e-4 tolerance: nearly every point near that sphere must be outside.
  auto scene = [](double g) {
    return json{{"version", 1},
                {"root", {{"op", "union"}, {"children", {{{"op", "sphere"}, {"radius", 1}, {"color", {1, g, 0}}},
                                                         {{"op", "translate"}, {"offset", {3, 0, 0}}, {"child", {{"op", "sphere"}, {"radius", 1}}}}}}}}};
  };
  Scene tested = scene_from(scene(0.5).dump()), reference = scene_from(scene(0.51).dump());
  PointSet pts = check_points(optimized(reference), 2000, 7);
  CompileOutput out = compile_scene(tested, CompileOptions{}, "test.json");
  gl::DistanceEvaluator gpu(gl_context(), out.glsl, out.uniforms, gl::FieldOutput::Colour);
  std::vector<glm::vec3> f;
  for (const auto& p : pts.points) f.push_back(glm::vec3(p));
  std::vector<glm::vec3> colours = gpu.evaluate_colours(f);
  ColourReport r = compare_colours(optimized(reference), pts.points, {colours.begin(), colours.end()}, "shader of another colour");
  INFO(r.summary());
  CHECK(r.outside > pts.points.size() / 3);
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

namespace {

// translate(o, translate(o, ... sphere)), `n` deep, as named nodes (no deep JSON nesting).
std::string translate_chain(int n, const std::string& offset) {
  json nodes = json::object();
  nodes["t0"] = json::parse(R"({"op": "sphere", "radius": 1})");
  for (int i = 1; i <= n; ++i)
    nodes["t" + std::to_string(i)] = {{"op", "translate"}, {"offset", json::parse(offset)}, {"child", "t" + std::to_string(i - 1)}};
  return json{{"version", 1}, {"nodes", nodes}, {"root", "t" + std::to_string(n)}}.dump();
}

}  // namespace

// Issue 11: the unoptimized float IR was held to the budget of the optimized IR's path ("longest
// path 2 nodes"), so a chain of 200 translates (200 roundings of p - o there, one after folding)
// failed the check falsely. Each comparison's budget now follows the IR its evaluator runs.
TEST_CASE("each evaluator's budget follows its own IR: a chain of 200 translates") {
  Scene s = scene_from(translate_chain(200, "[0.013, -0.021, 0.0071]"));
  PointSet pts = check_points(optimized(s), 20000, 5);
  gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
  require_within_policy(r.shader);
  require_within_policy(r.float_interpreter);
  require_within_policy(r.unoptimized);
  CHECK(r.shader.policy.path_length == 2);
  CHECK(r.unoptimized.policy.path_length == 201);
  // The optimized IR's own budget is still the tight one: at the surface, a few ulps of the unit.
  glm::dvec3 on_surface(2.6 + 1.0, -4.2, 1.42);
  CHECK(r.shader.policy.budget(on_surface, 0.0) < 1e-4);
}

// Issue 11: the budget was scene-wide, M = 1 + S + |p| with S the largest constant: one translate
// by 1e6 made it at least 6.7 units at every point, where float rounding near the moved sphere is a
// few ulps of 1 (p - 1e6 is exact there). Now each node counts the magnitudes it works on.
TEST_CASE("the budget follows the magnitudes on the path to each node") {
  Module far = optimized(scene_from(R"({"version": 1, "root": {"op": "translate", "offset": [1000000, 0, 0],
      "child": {"op": "sphere", "radius": 1}}})"));
  TolerancePolicy t = tolerance_policy(far);
  // Beside the sphere (p - o exact: 1000001.5 is a float): a sphere's budget at |q| = 1.5.
  double near_sphere = t.budget({1000001.5, 0.25, 0}, 0.52);
  CHECK(near_sphere < 1e-4);
  CHECK(near_sphere > 8 * std::ldexp(1.0, -23));
  // At the origin the distance is 1e6 itself: there the budget is ulps of 1e6, as it must be.
  double at_origin = t.budget({0, 0, 0}, 999999.0);
  CHECK(at_origin > 0.05);
  CHECK(at_origin < 10.0);
  // A float evaluation near the sphere is held to it.
  std::vector<glm::dvec3> pts;
  for (double dx : {-2.0, -1.0, -0.5, 0.0, 0.75, 1.0, 1.5})
    for (double y : {-1.0, 0.0, 0.625}) pts.push_back({1000000.0 + dx, y, 0.25});
  DifferentialReport r = compare_to_reference(far, pts, float_distances(far, pts), "float interpreter");
  INFO(r.summary());
  CHECK(r.ok());
  CHECK(r.worst.budget < 1e-4);
  // Three nested scale(1e-6) around a unit sphere: the sphere works on 1e18 |p|, but its errors are
  // scaled back by 1e-18 on the way up, so the budget is ulps of |p|, not of 1e18 |p|.
  Module tiny = optimize(lower_scene(scene_from(R"({"version": 1, "root": {"op": "scale", "factor": 1e-6, "child": {"op": "scale",
      "factor": 1e-6, "child": {"op": "scale", "factor": 1e-6, "child": {"op": "sphere", "radius": 1}}}}})")));
  for (const Module* m : {&tiny}) {
    TolerancePolicy tt = tolerance_policy(*m);
    double b = tt.budget({20, 0, 0}, 20.0);
    CHECK(b < 1e-3);
    CHECK(b > 20 * std::ldexp(1.0, -23));
  }
  Module tiny_lowered = lower_scene(scene_from(R"({"version": 1, "root": {"op": "scale", "factor": 1e-6, "child": {"op": "scale",
      "factor": 1e-6, "child": {"op": "scale", "factor": 1e-6, "child": {"op": "sphere", "radius": 1}}}}})"));
  CHECK(tolerance_policy(tiny_lowered).budget({20, 0, 0}, 20.0) < 1e-3);
}

// An honest budget still catches what is wrong: a sphere moved by 1e-3 beside a translate of 1e6.
TEST_CASE("a path-following budget still catches a wrong shader near a far-translated shape") {
  Scene right = scene_from(R"({"version": 1, "root": {"op": "translate", "offset": [1000000, 0, 0], "child": {"op": "sphere", "radius": 1}}})");
  Scene wrong = scene_from(R"({"version": 1, "root": {"op": "translate", "offset": [1000000, 0, 0], "child": {"op": "sphere", "radius": 1.001}}})");
  std::vector<glm::dvec3> pts;
  for (double dx : {-2.0, -1.5, 0.0, 1.25, 2.0}) pts.push_back({1000000.0 + dx, 0.5, 0});
  DifferentialReport r = compare_to_reference(optimized(right), pts, shader_distances(wrong, pts), "wrong shader");
  CHECK(r.outside == pts.size());  // the old budget there (6.7 units) let all of them pass
}

// Issue 11, found by the eval fuzzer (tests/fuzz/regressions/eval/eval-tiny-period-far-point.bin):
// a repeat of period 0.001 in y around a repeat_finite whose cell border lies at the outer cell's
// centre. At |y| = 4550 float's spacing is 0.0005, so no float evaluation can place the point in its
// cell, and the double field jumps by 0.58 inside one float step: such points are counted apart, not
// compared (a NaN there still fails), and points float can resolve are held to the budget as before.
TEST_CASE("cell borders met by a branch and its mirror image are reported apart") {
  // Random graphs (seed 40028, shrunk): a repeat intersected with its own y mirror. At a point on a
  // cell border each branch's float mod may land on either side of its own border, and the branches
  // see the point mirrored, so no neighbour shows the float answer: 81 of 20,000 points were
  // outside (0.19 off) before such points were counted as unresolvable.
  Scene s = scene_from(read_text(source_dir() + "/tests/fuzz/regressions/eval/mirror-and-repeat-borders.json"));
  PointSet pts = check_points(optimized(s), 20000, 1);
  gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
  require_within_policy(r.shader);
  require_within_policy(r.float_interpreter);
  CHECK(r.shader.unresolvable > 0);
  CHECK(r.shader.unresolvable < pts.points.size() / 20);  // only points on the borders
}

// The eval fuzzer (tests/fuzz/regressions/eval/cell-border-instances.json): a repeat of period
// 0.001 under 59 instances, whose copies meet their own cell borders in z at once. Each copy's float
// mod picks its side on its own, and a neighbour p + delta moves every copy alike, so no neighbour
// shows the mix (449 of 20,000 points were outside, 1400% of the budget). Two folds deciding borders
// in one direction make the point unresolvable; one fold reached twice with the same point decides
// once, and folds on different axes are what the diagonal neighbours cover.
TEST_CASE("cell borders decided by two copies at once are reported apart") {
  auto policy = [](const char* positions) {
    return tolerance_policy(optimized(scene_from(std::string(R"({"version": 1, "params": {"at": {"type": "vec3_array", "static": true,
        "default": )") + positions + R"(}}, "root": {"op": "instances", "positions": "at", "child": {"op": "repeat", "period": [0.01, 0, 0.01],
        "child": {"op": "sphere", "radius": 0.002}}}})")));
  };
  const glm::dvec3 on_border(0.005, 0.25, 0.0025);  // x on copy 0's border, z mid-cell
  // Copy 1 at x = 0.3: its point -0.295 lies on a border too (-29.5 periods).
  CHECK_FALSE(policy("[[0, 0, 0], [0.3, 0, 0]]").resolvable(on_border));
  // Copy 1 at x = 0.3025: -0.2975 is mid-cell, so one fold decides a border: the neighbours cover it.
  CHECK(policy("[[0, 0, 0], [0.3025, 0, 0]]").resolvable(on_border));
  // Two copies at one position are one evaluation of the fold at one point.
  CHECK(policy("[[0, 0, 0], [0, 0, 0]]").resolvable(on_border));
  // Copy 1 on a z border instead (z = 0.0025 + 0.0025 = 0.005): borders on two axes, one fold each.
  CHECK(policy("[[0, 0, 0], [0.3025, 0, -0.0025]]").resolvable(on_border));

  Scene s = scene_from(read_text(source_dir() + "/tests/fuzz/regressions/eval/cell-border-instances.json"));
  PointSet pts = check_points(optimized(s), 20000, 1);
  gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
  require_within_policy(r.shader);
  require_within_policy(r.float_interpreter);
  CHECK(r.shader.unresolvable > pts.cell_borders / 2);  // the points placed on cell borders
  CHECK(r.shader.unresolvable < pts.points.size() / 2);
}

TEST_CASE("points float cannot place in a repetition cell are reported apart") {
  auto scene_with_period_y = [](double period_y) {
    json j = json::parse(R"({"version": 1, "root": {"op": "repeat", "period": [1.608, 0.001, 2.196],
        "child": {"op": "repeat_finite", "period": 1.55, "count": [3, 4, 2],
          "child": {"op": "capsule", "a": [0.3, -0.2, 0.1], "b": [-0.1, 0.5, 0.2], "radius": 0.2}}}})");
    j["root"]["period"][1] = period_y;
    return optimized(scene_from(j.dump()));
  };
  Module tiny = scene_with_period_y(0.001);
  TolerancePolicy t = tolerance_policy(tiny);
  const glm::dvec3 far(809.848f, -4550.18f, 2166.01f), near(0.3f, 0.2f, 0.1f);
  CHECK_FALSE(t.resolvable(far));
  CHECK(t.resolvable(near));
  // 8 ulp of the point's magnitude reach half of 0.001 at |p| = 2^19 / 1000 = 524: a point at 400
  // is resolvable, one at 700 is not (the criterion, spec/tolerance.md).
  CHECK(t.resolvable({0.25, 400.0, 0.5}));
  CHECK_FALSE(t.resolvable({0.25, 700.0, 0.5}));
  // The same far point with a period float can resolve there (0.5 against a spacing of 0.0005).
  CHECK(tolerance_policy(scene_with_period_y(0.5)).resolvable(far));
  // A repeat_finite's borders end at (count - 1) * period / 2: past them its fold is a shift.
  Module finite = optimized(scene_from(R"({"version": 1, "root": {"op": "translate", "offset": [0, 0, 0],
      "child": {"op": "repeat_finite", "period": [0.002, 1, 1], "count": [5, 1, 1], "child": {"op": "sphere", "radius": 0.0005}}}})"));
  CHECK(tolerance_policy(finite).resolvable({3000.0, 0.0, 0.0}));

  std::vector<glm::dvec3> pts = {near, far, {0.25, 700.0, 0.5}, {1.0, -0.5, 0.25}};
  std::vector<double> tested = float_distances(tiny, pts);
  DifferentialReport r = compare_to_reference(tiny, pts, tested, "float interpreter");
  INFO(r.summary());
  CHECK(r.ok());
  CHECK(r.unresolvable == 2);
  CHECK(r.summary().find("2 not compared") != std::string::npos);
  CHECK(r.summary().find("compared 2 of 4 points (50.0%)") != std::string::npos);  // half: the floor, still enough
  // Fewer than half compared fails, however right the compared points are (issue 26).
  const std::vector<glm::dvec3> mostly_far = {far, {0.25, 700.0, 0.5}, near};
  DifferentialReport few = compare_to_reference(tiny, mostly_far, float_distances(tiny, mostly_far), "float interpreter");
  INFO(few.summary());
  CHECK(few.outside == 0);
  CHECK(few.unresolvable == 2);
  CHECK_FALSE(few.enough_compared());
  CHECK_FALSE(few.ok());
  CHECK(few.summary().find("FEWER THAN 50%") != std::string::npos);
  // Not compared is not "anything goes": a wrong value at a resolvable point still fails, and NaN
  // fails everywhere.
  tested[0] += 0.01;
  tested[1] = NAN;
  r = compare_to_reference(tiny, pts, tested, "broken interpreter");
  CHECK(r.outside == 2);
  CHECK(r.non_finite == 1);
  CHECK(r.unresolvable == 1);

  // The second case (the eval fuzzer again, tests/fuzz/regressions/eval/border-after-mirror-border.bin):
  // a point on a repeat's cell border that a mirror folds onto an inner repeat's border. The float
  // point may take either side of the inner border, but every point near p lands on one side of
  // it (the outer fold and the mirror fold both sides together), so no neighbour can show the
  // other: not compared. Off the borders, and at a border with no fold above, it is compared.
  Module nested = optimized(scene_from(R"({"version": 1, "root": {"op": "repeat", "period": [0, 0.001, 0],
      "child": {"op": "mirror", "axes": "y", "child": {"op": "repeat", "period": [0, 0.001, 0],
        "child": {"op": "capped_cone", "half_height": 1.5, "bottom_radius": 0.6, "top_radius": 0}}}}})"));
  TolerancePolicy tn = tolerance_policy(nested);
  CHECK_FALSE(tn.resolvable({0.25, 0.0015f, 0.5}));
  CHECK(tn.resolvable({0.25, 0.0012f, 0.5}));
  Module single = optimized(scene_from(R"({"version": 1, "root": {"op": "repeat", "period": [0, 0.001, 0],
      "child": {"op": "capped_cone", "half_height": 1.5, "bottom_radius": 0.6, "top_radius": 0}}})"));
  CHECK(tolerance_policy(single).resolvable({0.25, 0.0015f, 0.5}));  // the neighbours cover a lone border
}

// llvmpipe (the CI renderer) ends every loop of a shader invocation once their passes together reach
// 65,535 (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS), after which a shader's values are not the scene's:
// random graphs (seed 40811) nested instances 29 x 34 x 56 deep and the shader was 0.054 off. The
// compiler bounds the loop passes of sceneSDF (glsl/loop_bound.cpp); the check does not run a
// shader past the renderer's limit, and random graphs are drawn again until they fit.
TEST_CASE("the loop bound holds llvmpipe's limit on both sides and the check says when it cannot run the shader") {
  // Spheres in a grid: the inner instances along x, the outer along y; unculled, sceneSDF's loops
  // pass outer * (inner + 1) times, one pass per copy and one failing test per loop.
  auto grid = [](int outer, int inner) {
    json xs = json::array(), ys = json::array();
    for (int i = 0; i < inner; ++i) xs.push_back({0.1 * i, 0.0, 0.0});
    for (int j = 0; j < outer; ++j) ys.push_back({0.0, 0.1 * j, 0.0});
    json scene = {{"version", 1},
                  {"params", {{"xs", {{"type", "vec3_array"}, {"static", true}, {"default", xs}}},
                              {"ys", {{"type", "vec3_array"}, {"static", true}, {"default", ys}}}}},
                  {"root", {{"op", "instances"}, {"positions", "ys"},
                            {"child", {{"op", "instances"}, {"positions", "xs"}, {"child", {{"op", "sphere"}, {"radius", 0.01}}}}}}}};
    return scene_from(scene.dump());
  };
  auto last_copy_value = [&](int outer, int inner, double* bound) {
    CompileOptions o;
    o.cull = false;
    CompileOutput out = compile_scene(grid(outer, inner), o, "grid.json");
    *bound = out.loop_iterations;
    gl::DistanceEvaluator gpu(gl_context(), out.glsl, out.uniforms);
    // At the centre of the last copy, which the last passes of both loops evaluate: -0.01.
    return gpu.evaluate({glm::vec3(0.1f * static_cast<float>(inner - 1), 0.1f * static_cast<float>(outer - 1), 0.0f)})[0];
  };
  double bound = 0;
  // 255 x 256 + 1 passes (each inner loop's failing pass, and the outer one's with the inner loop
  // masked): within the limit, the last copy is reached.
  CHECK(last_copy_value(255, 255, &bound) == Approx(-0.01).margin(1e-5));  // float rounding of 0.1 * 254
  CHECK(bound <= kLlvmpipeLoopLimit);
  // 256 x 257 + 1 = 65,793 passes: past it. On llvmpipe the loops stop short of the last copy (this
  // asserts the renderer fact the bound exists for; another driver runs them all).
  const float past = last_copy_value(256, 256, &bound);
  CHECK(bound > kLlvmpipeLoopLimit);
  if (gl_context().is_llvmpipe()) CHECK(past > 0.05f);
  else CHECK(past == Approx(-0.01).margin(1e-5));

  std::vector<glm::dvec3> pts = {{0, 0, 0}, {1.0, 0.5, 0.25}};
  gl::ShaderCheck r = gl::check_scene(gl_context(), grid(256, 256), pts);
  INFO(r.text());
  if (gl_context().is_llvmpipe()) {
    CHECK_FALSE(r.ok());
    CHECK(r.shader_not_run.find("not run") != std::string::npos);
    CHECK(r.shader.points == 0);
    CHECK(r.text().find("NOT CHECKED") != std::string::npos);
  }
  CHECK(r.float_interpreter.ok());  // the interpreters are still held to the reference
  CHECK(r.float_interpreter.points == pts.size());
}

// The bound against llvmpipe's own count: sceneSDF renamed, and after it a loop that counts the
// passes the invocation has left of its 65,535, at every point of a batch (the lanes share one
// counter). Scenes: every example (union tables, instances, culled unions), the grids culled and
// not, and random graphs with long arrays and unions as `sdfc fuzz` draws them.
TEST_CASE("the loop bound is at least the loop passes llvmpipe counts") {
  auto passes_used = [](const CompileOutput& out, const std::vector<glm::dvec3>& pts) {
    std::string glsl = out.glsl;
    for (std::size_t i = glsl.find("sceneSDF("); i != std::string::npos; i = glsl.find("sceneSDF(", i))
      glsl.replace(i, 9, "sdfc_measured_scene(");
    // The loop's count depends on d so that no compiler can fold it away.
    glsl += "float sceneSDF(vec3 p) {\n  float d = sdfc_measured_scene(p);\n  int left = 0;\n"
            "  for (int i = 0; i < 200000 + (d == 1234.5678 ? 1 : 0); ++i) ++left;\n  return float(left);\n}\n";
    gl::DistanceEvaluator gpu(gl_context(), glsl, out.uniforms);
    std::vector<glm::vec3> f;
    for (const auto& p : pts) f.push_back(glm::vec3(p));
    std::vector<double> used;
    for (float left : gpu.evaluate(f)) used.push_back(gl_context().is_llvmpipe() ? 65535.0 - left : 200000.0 - left);
    return used;
  };
  std::vector<std::pair<std::string, Scene>> scenes;
  for (const auto& path : example_paths()) scenes.push_back({path, scene_from(read_text(path))});
  RandomSceneOptions options;
  options.long_list_probability = 0.04;
  options.long_array_probability = 0.3;
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
    scenes.push_back({"random graph " + std::to_string(seed), scene_from(random_scene(seed, options).dump())});
  std::size_t measured = 0, with_loops = 0;
  for (const auto& [name, scene] : scenes)
    for (bool cull : {true, false}) {
      CompileOptions o;
      o.cull = cull;
      CompileOutput out = compile_scene(scene, o, "measured.json");
      if (out.loop_iterations > kLlvmpipeLoopLimit) continue;  // llvmpipe's count ends there
      PointSet pts = check_points(out.module, 600, 1);
      std::vector<double> used = passes_used(out, pts.points);
      const double most = *std::max_element(used.begin(), used.end());
      INFO(name << (cull ? " culled" : " unculled") << ": bound " << out.loop_iterations << ", llvmpipe's count up to " << most);
      CHECK(most <= out.loop_iterations);
      if (!gl_context().is_llvmpipe()) CHECK(most == 0.0);  // no limit: the counting loop ran all of its passes
      ++measured;
      if (most > 0.0) ++with_loops;
    }
  CHECK(measured >= scenes.size());  // most of them fit
  CHECK(with_loops >= 10);
}
