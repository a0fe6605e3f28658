// Numerically hard cases, each on the interpreter (float and double) and on the shader alike:
// every result finite and correct. Tolerances are stated per test.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "check/random_scene.h"
#include "check/sample_points.h"
#include "check/tolerance.h"
#include "ir/value_math.h"
#include "support/gl_fixture.h"
#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

struct Values {
  std::vector<double> f32, f64, shader;
};

Values evaluate_all(const std::string& json, const std::vector<glm::dvec3>& pts) {
  Scene s = scene_from(json);
  Module m = optimize(lower_scene(s));
  Values v;
  Evaluator<double> ed(m);
  for (const auto& p : pts) v.f64.push_back(ed.distance_at(p));
  v.f32 = float_distances(m, pts);
  v.shader = shader_distances(s, pts);
  return v;
}

void require_finite(const Values& v) {
  for (std::size_t i = 0; i < v.f64.size(); ++i) {
    INFO("point " << i << ": f64 " << v.f64[i] << " f32 " << v.f32[i] << " shader " << v.shader[i]);
    REQUIRE(std::isfinite(v.f64[i]));
    REQUIRE(std::isfinite(v.f32[i]));
    REQUIRE(std::isfinite(v.shader[i]));
  }
}

// Every side within `tol` of `expected[i]`.
void require_near(const Values& v, const std::vector<double>& expected, double tol) {
  require_finite(v);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO("point " << i << ": expected " << expected[i] << " f64 " << v.f64[i] << " f32 " << v.f32[i] << " shader " << v.shader[i]);
    CHECK(std::fabs(v.f64[i] - expected[i]) <= tol);
    CHECK(std::fabs(v.f32[i] - expected[i]) <= tol);
    CHECK(std::fabs(v.shader[i] - expected[i]) <= tol);
  }
}

std::vector<glm::dvec3> line(double from, double to, int n) {
  std::vector<glm::dvec3> pts;
  for (int i = 0; i < n; ++i) pts.push_back({from + (to - from) * i / (n - 1), 0.3, -0.2});
  return pts;
}

std::string blend(const std::string& op, const std::string& k, const std::string& kernel) {
  return R"({"version": 1, "root": {"op": ")" + op + R"(", "k": )" + k + R"(, "kernel": ")" + kernel +
         R"(", "children": [{"op": "sphere", "radius": 1}, {"op": "translate", "offset": [1.5, 0, 0], "child": {"op": "box", "half_size": 0.5}}]}})";
}

std::string uniform_k_blend(const std::string& op, double k, const std::string& kernel) {
  // k from a uniform: the shader's own guard decides, not the optimizer.
  return R"({"version": 1, "params": {"k": {"type": "float", "default": )" + std::to_string(k) +
         R"(, "min": 0, "max": 100}}, "root": {"op": ")" + op + R"(", "k": {"param": "k"}, "kernel": ")" + kernel +
         R"(", "children": [{"op": "sphere", "radius": 1}, {"op": "translate", "offset": [1.5, 0, 0], "child": {"op": "box", "half_size": 0.5}}]}})";
}

const char* kKernels[] = {"quadratic", "cubic", "exponential"};

std::string scene_of_leaf(const std::string& leaf) { return R"({"version": 1, "root": )" + leaf + "}"; }

}  // namespace

TEST_CASE("smooth blends at k = 0 equal the hard operation exactly") {
  auto pts = line(-3, 4, 71);
  for (const char* kernel : kKernels) {
    for (const char* ops : {"union", "intersection", "subtraction"}) {
      std::string hard = std::string(R"({"version": 1, "root": {"op": ")") + ops +
                         R"(", "children": [{"op": "sphere", "radius": 1}, {"op": "translate", "offset": [1.5, 0, 0], "child": {"op": "box", "half_size": 0.5}}]}})";
      Values h = evaluate_all(hard, pts);
      INFO(ops << " " << kernel);
      for (double k : {0.0}) {
        Values u = evaluate_all(uniform_k_blend(std::string("smooth_") + ops, k, kernel), pts);
        require_finite(u);
        for (std::size_t i = 0; i < pts.size(); ++i) {
          CHECK(u.f32[i] == h.f32[i]);       // exactly: the guard returns min/max itself
          CHECK(u.shader[i] == h.shader[i]);
          CHECK(u.f64[i] == h.f64[i]);
        }
      }
    }
  }
}

TEST_CASE("smooth blends at tiny k (1e-30) are finite and equal the hard operation to rounding") {
  auto pts = line(-3, 4, 71);
  for (const char* kernel : kKernels) {
    Values hard = evaluate_all(blend("smooth_union", "0", kernel), pts);
    Values tiny = evaluate_all(uniform_k_blend("smooth_union", 1e-30, kernel), pts);
    Values tiny_literal = evaluate_all(blend("smooth_union", "1e-30", kernel), pts);
    INFO(kernel);
    // The blend moves the result by at most k (exponential: k*log2(2) = k): 1e-30, far below float
    // resolution of these O(1) distances; 1e-6 covers float rounding of the inputs themselves.
    require_near(tiny, hard.f64, 1e-6);
    require_near(tiny_literal, hard.f64, 1e-6);
  }
}

TEST_CASE("exponential blends at large k stay finite far away (no underflow to log2(0))") {
  // k = 32 with distances beyond 4.7 underflows exp2(-k*d) in the unshifted form (numerics.md).
  std::vector<glm::dvec3> pts;
  for (double x : {5.0, 10.0, 50.0, 200.0, 1000.0}) pts.push_back({x, x, 0});
  for (double k : {0.03125, 32.0}) {
    // Here k is the blend radius; the article's k = 32 is 1/k = 32, so test both spellings.
    Values v = evaluate_all(uniform_k_blend("smooth_union", k, "exponential"), pts);
    require_finite(v);
    Values hard = evaluate_all(R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
        {"op": "translate", "offset": [1.5, 0, 0], "child": {"op": "box", "half_size": 0.5}}]}})", pts);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      INFO("k " << k << " point " << i);
      // Within [min - k, min]: the exponential kernel lowers the minimum by at most k*log2(2) = k.
      CHECK(v.f64[i] <= hard.f64[i] + 1e-12);
      CHECK(v.f64[i] >= hard.f64[i] - k - 1e-12);
      CHECK(std::fabs(v.shader[i] - v.f64[i]) <= 1e-5 * std::max(1.0, std::fabs(v.f64[i])));
    }
  }
}

TEST_CASE("repetition on negative coordinates uses floor-based mod") {
  const char* scene = R"({"version": 1, "root": {"op": "repeat", "period": [2, 0, 0],
      "child": {"op": "translate", "offset": [0.25, 0, 0], "child": {"op": "sphere", "radius": 0.5}}}})";
  // x = -1.75 is in the cell centred at -2; local x = 0.25: at the sphere centre. C's fmod would
  // give local x = 0.25 - 2 = ... a different cell, and a distance of 1.5 instead of -0.5.
  std::vector<glm::dvec3> pts = {{-1.75, 0, 0}, {0.25, 0, 0}, {-5.75, 0, 0}, {-0.25, 0, 0}};
  Values v = evaluate_all(scene, pts);
  require_near(v, {-0.5, -0.5, -0.5, 0.0}, 1e-6);  // float rounding of O(1) values
}

TEST_CASE("repetition on cell borders and at mod(x x) is finite and agrees with one side") {
  const char* scene = R"({"version": 1, "root": {"op": "repeat", "period": [2, 2, 2], "child": {"op": "sphere", "radius": 0.5}}})";
  // Cell borders are at odd coordinates (x = 1: mod(x + 1, 2) = mod(2, 2), the mod(x, x) case);
  // even coordinates are cell centres.
  std::vector<glm::dvec3> pts = {{1, 0, 0}, {-1, 0, 0}, {2, 0, 0}, {-2, 0, 0}, {1, 1, 1}, {3, -3, 5}};
  Values v = evaluate_all(scene, pts);
  // The sphere is symmetric and fits its cell, so both sides of a border agree: |local| = 1 -> 0.5.
  require_near(v, {0.5, 0.5, -0.5, -0.5, std::sqrt(3.0) - 0.5, std::sqrt(3.0) - 0.5}, 1e-6);
}

TEST_CASE("a repeat period of 0 leaves that axis alone") {
  const char* scene = R"({"version": 1, "root": {"op": "repeat", "period": [0, 3, 0], "child": {"op": "sphere", "radius": 1}}})";
  std::vector<glm::dvec3> pts = {{5, 0, 0}, {5, 3, 0}, {0, 4.5, 0}, {-7, -6, 2}};
  Values v = evaluate_all(scene, pts);
  require_near(v, {4.0, 4.0, 0.5, std::sqrt(49.0 + 4.0) - 1.0}, 1e-5);  // float ulps at |p| ~ 7
  // The same from a uniform period with zero components (bounds [0, 0]: no other interval from 0 is
  // a valid period), so the shader's and the interpreter's own guards decide, not the optimizer; and
  // repeat_finite's, whose zero period leaves the axis alone whatever the count.
  for (const char* uniform : {
           R"({"version": 1, "params": {"c": {"type": "vec3", "default": [0, 3, 0], "min": [0, 0.001, 0], "max": [0, 5, 0]}},
               "root": {"op": "repeat", "period": {"param": "c"}, "child": {"op": "sphere", "radius": 1}}})",
           R"({"version": 1, "params": {"c": {"type": "float", "default": 0, "min": 0, "max": 0}},
               "root": {"op": "repeat", "period": [{"param": "c"}, 3, {"param": "c"}], "child": {"op": "sphere", "radius": 1}}})",
           R"({"version": 1, "params": {"c": {"type": "vec3", "default": [0, 3, 0], "min": [0, 0.001, 0], "max": [0, 5, 0]}},
               "root": {"op": "repeat_finite", "period": {"param": "c"}, "count": [5, 1001, 3], "child": {"op": "sphere", "radius": 1}}})"}) {
    INFO(uniform);
    Values u = evaluate_all(uniform, pts);
    require_near(u, {4.0, 4.0, 0.5, std::sqrt(49.0 + 4.0) - 1.0}, 1e-5);
  }
}

TEST_CASE("finite repetition equals the brute-force union of all its instances") {
  const char* finite = R"({"version": 1, "root": {"op": "repeat_finite", "period": [1.5, 2, 0], "count": [3, 2, 1],
      "child": {"op": "box", "half_size": [0.4, 0.3, 0.5]}}})";
  std::string brute = R"({"version": 1, "root": {"op": "union", "children": [)";
  bool first = true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) {
      double x = (i - 1) * 1.5, y = (j - 0.5) * 2;
      brute += std::string(first ? "" : ",") + R"({"op": "translate", "offset": [)" + std::to_string(x) + "," + std::to_string(y) +
               R"(, 0], "child": {"op": "box", "half_size": [0.4, 0.3, 0.5]}})";
      first = false;
    }
  brute += "]}}";
  // Boxes that fit their cells and are symmetric: the nearest copy is the one in the point's cell,
  // so the fold is exact near the copies; far outside the grid, the clamped fold is a bound only.
  auto pts = random_points(5, 3000, 2.0);
  Values f = evaluate_all(finite, pts);
  Values b = evaluate_all(brute, pts);
  require_finite(f);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    INFO("point " << i);
    CHECK(f.f64[i] >= b.f64[i] - 1e-12);  // never more negative than the union: never inside a gap
    if (b.f64[i] < 0.2) CHECK(std::fabs(f.f64[i] - b.f64[i]) <= 1e-12);  // exact near the surface
    CHECK(std::fabs(f.shader[i] - f.f64[i]) <= 1e-5);
  }
}

TEST_CASE("gradients at a primitive's centre and on symmetry planes and at degenerate rotation axes are finite") {
  const char* scenes[] = {
      R"({"version": 1, "root": {"op": "sphere", "radius": 1}})",
      R"({"version": 1, "root": {"op": "box", "half_size": 1}})",
      R"({"version": 1, "root": {"op": "mirror", "axes": "xyz", "child": {"op": "translate", "offset": [1, 1, 1], "child": {"op": "sphere", "radius": 0.5}}}})",
      R"({"version": 1, "params": {"axis": {"type": "vec3", "default": [0, 0, 0]}},
          "root": {"op": "rotate", "axis": {"param": "axis"}, "angle": 30, "child": {"op": "box", "half_size": [1, 0.5, 0.25]}}})",
  };
  std::vector<glm::dvec3> pts = {{0, 0, 0}, {0, 1, 0}, {1, 0, 1}, {0, 0, 2}};
  for (const char* json : scenes) {
    INFO(json);
    Module m = optimize(lower_scene(scene_from(json)));
    Evaluator<Dual<double>> dual(m);
    Evaluator<double> plain(m);
    for (const auto& p : pts) {
      DistanceGradient g = gradient_at(dual, p);
      REQUIRE(std::isfinite(g.distance));
      REQUIRE(std::isfinite(g.gradient.x));
      REQUIRE(std::isfinite(g.gradient.y));
      REQUIRE(std::isfinite(g.gradient.z));
      CHECK(glm::length(g.gradient) <= 1.0 + 1e-12);
    }
    // The shader's tetrahedral normal (as the full shader computes it) at the same points.
    std::vector<glm::dvec3> probe;
    const double h = 0.0005;
    for (const auto& p : pts)
      for (glm::dvec3 k : {glm::dvec3(1, -1, -1), glm::dvec3(-1, -1, 1), glm::dvec3(-1, 1, -1), glm::dvec3(1, 1, 1)}) probe.push_back(p + k * h);
    auto d = shader_distances(scene_from(json), probe);
    for (double v : d) REQUIRE(std::isfinite(v));
  }
}

TEST_CASE("dual-number gradients agree with central differences") {
  for (const auto& path : example_paths()) {
    Module m = optimize(lower_scene(scene_from(read_text(path))));
    Evaluator<Dual<double>> dual(m);
    Evaluator<double> plain(m);
    std::size_t compared = 0;
    for (const auto& p : random_points(9, 400, 4.0)) {
      DistanceGradient g = gradient_at(dual, p);
      glm::dvec3 fd = finite_difference_gradient(plain, p, 1e-6);
      // Central differences are O(h^2) accurate where the field is smooth; skip kinks (min/max seams,
      // box edges) where the two one-sided slopes differ: there the FD gradient has a norm below 1.
      if (std::fabs(glm::length(fd) - glm::length(g.gradient)) > 1e-3) continue;
      ++compared;
      INFO(path << " at " << p.x << " " << p.y << " " << p.z);
      CHECK(glm::length(g.gradient - fd) <= 1e-5);  // h^2 * |third derivative| plus 1e-16 / h rounding
    }
    CHECK(compared > 300);
  }
}

TEST_CASE("zero-size and degenerate primitives are finite and correct") {
  struct Case {
    const char* node;
    glm::dvec3 p;
    double expected;
  };
  const Case cases[] = {
      {R"({"op": "sphere", "radius": 0})", {0, 0, 0}, 0.0},
      {R"({"op": "sphere", "radius": 0})", {3, 4, 0}, 5.0},
      {R"({"op": "box", "half_size": [1, 0, 1]})", {0, 2, 0}, 2.0},
      {R"({"op": "box", "half_size": 0})", {0, 0, 0}, 0.0},
      {R"({"op": "torus", "major_radius": 1, "minor_radius": 0})", {1, 0, 0}, 0.0},
      {R"({"op": "torus", "major_radius": 0, "minor_radius": 0})", {0, 2, 0}, 2.0},
      {R"({"op": "capsule", "a": [1, 1, 1], "b": [1, 1, 1], "radius": 0.5})", {1, 1, 3}, 1.5},
      {R"({"op": "capped_cylinder", "half_height": 0, "radius": 1})", {0, 1, 0}, 1.0},
      {R"({"op": "capped_cone", "half_height": 1, "bottom_radius": 0, "top_radius": 0})", {0, 0, 0}, 0.0},
      {R"({"op": "octahedron", "size": 0})", {0, 0, 0}, 0.0},
      {R"({"op": "round_box", "half_size": 0.5, "radius": 0.5})", {2, 0, 0}, 1.5},
      {R"({"op": "onion", "thickness": 0, "child": {"op": "sphere", "radius": 1}})", {0, 0, 0}, 1.0},
      {R"({"op": "ellipsoid", "radii": [1, 1, 1]})", {0, 0, 0}, -1.0},
  };
  for (const auto& c : cases) {
    INFO(c.node);
    Values v = evaluate_all(std::string(R"({"version": 1, "root": )") + c.node + "}", {c.p});
    require_near(v, {c.expected}, 1e-6);  // float rounding of O(1) values
  }
}

TEST_CASE("coordinates far from the origin: within budget to 1e4 and finite beyond") {
  const char* scene = R"({"version": 1, "root": {"op": "union", "children": [
      {"op": "repeat", "period": [4, 0, 4], "child": {"op": "sphere", "radius": 1}},
      {"op": "plane", "normal": [0, 1, 0], "offset": -2}]}})";
  Scene s = scene_from(scene);
  Module m = optimize(lower_scene(s));
  std::vector<glm::dvec3> valid, beyond;
  for (double r : {1e3, 3e3, 1e4}) valid.push_back({r + 0.3, 0.2, -r - 0.7});
  for (double r : {1e5, 1e6, 1e7, 1e8}) beyond.push_back({r + 0.3, 0.2, -r - 0.7});
  DifferentialReport in_range = compare_to_reference(m, valid, shader_distances(s, valid), "shader");
  INFO(in_range.summary());
  CHECK(in_range.ok());
  // Past the documented range the float grid is coarser than the features (ulp(1e7) = 1): results
  // stay finite but are no longer the distance of the scene the user wrote.
  auto far = shader_distances(s, beyond);
  for (double d : far) CHECK(std::isfinite(d));
  Evaluator<float> ef(m);
  for (const auto& p : beyond) CHECK(std::isfinite(ef.distance_at(p)));
}

TEST_CASE("extreme but valid sizes stay finite and within the policy") {
  for (const char* json : {R"({"version": 1, "root": {"op": "sphere", "radius": 1e-6}})",
                           R"({"version": 1, "root": {"op": "sphere", "radius": 1e6}})",
                           R"({"version": 1, "root": {"op": "box", "half_size": [1e-5, 1e5, 1]}})",
                           R"({"version": 1, "root": {"op": "scale", "factor": 1e-4, "child": {"op": "torus", "major_radius": 1, "minor_radius": 0.1}}})",
                           R"({"version": 1, "root": {"op": "scale", "factor": 1e4, "child": {"op": "octahedron", "size": 1}}})",
                           R"({"version": 1, "root": {"op": "smooth_union", "k": 1e4, "kernel": "exponential", "children": [{"op": "sphere", "radius": 1}, {"op": "sphere", "radius": 2}]}})"}) {
    INFO(json);
    Scene s = scene_from(json);
    Module m = optimize(lower_scene(s));
    PointSet pts = check_points(m, 2000, 4);
    gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
    INFO(r.shader.summary());
    CHECK(r.ok());
  }
}

// Issue 11: on dual numbers the polynomial blends followed min()'s branch derivative, so on the seam
// (children equal) the gradient was (3a' - b') / 2: (2, 0, 0) at the origin between two unit spheres
// at x = -1 and x = 1 where it is 0, and a norm of 1.80 at (0, 0.5, 0.3) where it is
// (0, 0.5, 0.3) / sqrt(1.34) = (0, 0.432, 0.259).
TEST_CASE("dual-number gradients of smooth blends are exact on the seam and around it") {
  for (const char* kernel : kKernels) {
    for (const char* op : {"smooth_union", "smooth_intersection", "smooth_subtraction"}) {
      for (double k : {0.1, 0.5, 2.0}) {
        std::string json = std::string(R"({"version": 1, "root": {"op": ")") + op + R"(", "k": )" + std::to_string(k) +
                           R"(, "kernel": ")" + kernel + R"(", "children": [
            {"op": "translate", "offset": [-1, 0, 0], "child": {"op": "sphere", "radius": 1}},
            {"op": "translate", "offset": [1, 0, 0], "child": {"op": "sphere", "radius": 1}}]}})";
        INFO(kernel << " " << op << " k = " << k);
        Module m = optimize(lower_scene(scene_from(json)));
        Evaluator<Dual<double>> dual(m);
        Evaluator<double> plain(m);
        if (std::string(op) == "smooth_union") {
          // The children are equal on x = 0 and their gradients mirror each other: the blend's
          // gradient is their mean, exactly (to double rounding: 1e-12).
          DistanceGradient o = gradient_at(dual, {0, 0, 0});
          CHECK(glm::length(o.gradient) <= 1e-12);
          DistanceGradient g = gradient_at(dual, {0, 0.5, 0.3});
          glm::dvec3 expected = glm::dvec3(0, 0.5, 0.3) / std::sqrt(1.34);
          CHECK(glm::length(g.gradient - expected) <= 1e-12);
        }
        // On the seam and beside it (inside and outside the blend band), against central differences:
        // the field is smooth there (polynomial in the children's distances, which are smooth off the
        // spheres' centres), so h = 1e-6 gives O(h^2) + 1e-16 / h, well within 1e-6.
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-2.0, 2.0);
        std::size_t compared = 0;
        for (int i = 0; i < 300; ++i) {
          glm::dvec3 p(i % 3 == 0 ? 0.0 : u(rng) * 0.1, u(rng), u(rng));
          DistanceGradient g = gradient_at(dual, p);
          glm::dvec3 fd = finite_difference_gradient(plain, p, 1e-6);
          // Kinks of the blend's band edge are C1 (quadratic) or C2 (cubic); only the hard kernel
          // limit and the spheres' centres are not differentiable, and no point here is near those.
          INFO("at " << p.x << " " << p.y << " " << p.z << ": dual " << g.gradient.x << " " << g.gradient.y << " "
                     << g.gradient.z << ", differences " << fd.x << " " << fd.y << " " << fd.z);
          CHECK(glm::length(g.gradient - fd) <= 1e-6);
          ++compared;
        }
        CHECK(compared == 300);
      }
    }
  }
}

// Issue 11: length() of a vector past about 1.8e19 overflowed float (three nested scale(1e-6) make
// the sphere's point 1e18 |p|, so |p| >= 18.5 gave +inf). Every kind's lengths now scale by 2^-66
// from 2^62 up.
TEST_CASE("lengths past 1.8e19 do not overflow: nested tiny scales around every primitive") {
  std::vector<std::pair<std::string, const NodeKind*>> leaves;
  for (const auto& k : catalogue())
    if (k.category == Category::Primitive) leaves.push_back({sample_node(k, 0).dump(), &k});
  std::vector<glm::dvec3> pts;
  for (double r : {18.5, 20.0, 100.0, 1e3, 1e4}) pts.push_back({r, -0.3 * r, 0.2 * r});
  for (const auto& [leaf, kind] : leaves) {
    std::string json = std::string(R"({"version": 1, "root": {"op": "scale", "factor": 1e-6, "child": {"op": "scale", "factor": 1e-6,
        "child": {"op": "scale", "factor": 1e-6, "child": )") + leaf + "}}}}";
    INFO(leaf);
    Values v = evaluate_all(json, pts);
    require_finite(v);
    // Against the double reference (which never overflowed: 1e22 is a small double). Float: p / 1e-18
    // (up to three divisions, 2.5 ulp each on the GPU), the lengths (3 ulp) and the products back:
    // within 2e-6 relative, that is 16 ulps of float.
    std::vector<double> unopt = float_distances(lower_scene(scene_from(json)), pts);  // the three scales kept
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double expected = v.f64[i];
      INFO("point " << i << ": f64 " << v.f64[i] << " f32 " << v.f32[i] << " shader " << v.shader[i] << " unoptimized " << unopt[i]);
      // At 1e18 |p| an exact bounded shape is a point, so its distance is |p| to within its size times
      // 1e-18 (bounds such as the ellipsoid's scale the components instead; planes and infinite
      // cylinders are not points).
      if (kind->exactness == Exactness::Exact && scene_bounds(optimize(lower_scene(scene_from(scene_of_leaf(leaf))))).bounded_all())
        CHECK(std::fabs(expected - glm::length(pts[i])) <= 1e-12 * glm::length(pts[i]));
      CHECK(std::fabs(v.f32[i] - expected) <= 2e-6 * std::fabs(expected));
      CHECK(std::fabs(v.shader[i] - expected) <= 2e-6 * std::fabs(expected));
      CHECK(std::fabs(unopt[i] - expected) <= 2e-6 * std::fabs(expected));
    }
  }
}

TEST_CASE("sdf_length equals length below 2^62 and stays finite and within 2 ulp above and saturates past the largest float") {
  using cpu::V3;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    V3<float> v(u(rng), u(rng), u(rng));
    for (float s : {1.0f, 1e10f, 1e18f, 2e18f}) {
      V3<float> w = v * s;
      if (cpu::length(w) < 0x1p62f) CHECK(cpu::sdf_length(w) == cpu::length(w));  // bit for bit
    }
    for (float s : {5e18f, 1e19f, 1e25f, 1e37f}) {
      V3<float> w = v * s;
      double exact = std::sqrt(double(w.x) * w.x + double(w.y) * w.y + double(w.z) * w.z);
      float l = cpu::sdf_length(w);
      REQUIRE(std::isfinite(l));
      CHECK(std::fabs(double(l) - exact) <= 2.0 * std::ldexp(1.0, std::ilogb(exact) - 23));  // 2 ulp: the sum and the sqrt
    }
  }
  CHECK(cpu::sdf_length(V3<float>(3e38f, 0, 0)) == 3e38f);
  // 4.2e38 is past every float: the largest float, the nearest below it (issue 26: inf - inf in a
  // primitive then made NaN).
  CHECK(cpu::sdf_length(V3<float>(3e38f, 3e38f, 0)) == std::numeric_limits<float>::max());
}

// Issue 11: sin and cos of a float angle of 1e6 degrees (17453.293 radians, float ulp 0.002) were
// visibly off, and only the unoptimized IR computed them in float. Constant angles are now reduced
// mod 360 in double at lowering, uniform ones in float (GLSL mod) before the radians.
TEST_CASE("large rotation angles are reduced before they reach float") {
  const char* scenes[] = {
      R"({"version": 1, "root": {"op": "rotate", "axis": [0, 0, 1], "angle": 1000000, "child": {"op": "box", "half_size": [2, 0.5, 0.25]}}})",
      R"({"version": 1, "root": {"op": "rotate", "axis": [1, 2, 3], "angle": 30000, "child": {"op": "box", "half_size": [2, 0.5, 0.25]}}})",
      R"({"version": 1, "root": {"op": "rotate", "euler": [1000000.3, -30000, 7200045], "child": {"op": "box", "half_size": [2, 0.5, 0.25]}}})",
      R"({"version": 1, "params": {"a": {"type": "float", "default": 1000000, "min": -2000000, "max": 2000000}},
          "root": {"op": "rotate", "axis": [0, 1, 0], "angle": {"param": "a"}, "child": {"op": "box", "half_size": [2, 0.5, 0.25]}}})",
      R"({"version": 1, "params": {"e": {"type": "vec3", "default": [30000, -1000000, 90000]}},
          "root": {"op": "rotate", "euler": {"param": "e"}, "child": {"op": "box", "half_size": [2, 0.5, 0.25]}}})",
  };
  for (const char* json : scenes) {
    INFO(json);
    Scene s = scene_from(json);
    Module m = optimize(lower_scene(s));
    PointSet pts = check_points(m, 3000, 2);
    gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
    INFO(r.shader.summary() << "\n" << r.float_interpreter.summary() << "\n" << r.unoptimized.summary());
    CHECK(r.ok());
  }
  // The lowered constant is the reduced angle (exact: fmod), so every evaluator sees 280 degrees.
  Module lowered = lower_scene(scene_from(scenes[0]));
  bool found = false;
  for (const auto& n : lowered.nodes())
    if (n.is_const() && n.data.size() == 1 && n.data[0] == 280.0) found = true;
  CHECK(found);
  // A turn of 1e6 degrees is one of 280 degrees, in every precision (the float path reduces
  // 1e6 exactly: 360 * 2777 is a float).
  float sf, cf, s280f, c280f;
  degree_sincos(1e6f, sf, cf);
  degree_sincos(280.0f, s280f, c280f);
  CHECK(sf == s280f);
  CHECK(cf == c280f);
  double sd, cd;
  degree_sincos(1e6, sd, cd);
  CHECK(std::fabs(sd - std::sin(280.0 * 3.14159265358979323846 / 180.0)) <= 1e-15);
}

// Issue 26: float overflow inside a kind gave NaN or inf where the distance is finite: a twist of
// rate 3600 at y = 6e36 (rate * y in radians past the largest float, then sin(inf)), a displace of
// frequency 1000 at x = 1e36, a scale of 1e-6 at x = 1e33 (p / s = 1e39). Every kind, at its sample
// fields and with each ranged field at either end of its range (the largest rates, amplitudes and
// frequencies, the smallest and largest factors), is evaluated at points from 1e30 to 3e38 on each
// axis (past 3.4e38 a coordinate is no float): float and double interpreters and the shader.
namespace {

nlohmann::json with_field(nlohmann::json scene, const FieldSpec& f, double v) {
  scene["root"][f.name] = f.type == FieldType::Vec3 ? nlohmann::json{v, v, v} : nlohmann::json(v);
  return scene;
}

bool loads(const nlohmann::json& scene) {
  DiagnosticSink sink("far.json");
  Scene s;
  return load_scene_text(scene.dump(), sink, s);
}

std::vector<glm::dvec3> far_points() {
  std::vector<glm::dvec3> pts;
  for (double m : {1e30, 1e33, 1e36, 6e36, 3e38}) {
    for (int a = 0; a < 3; ++a)
      for (double sign : {1.0, -1.0}) {
        glm::dvec3 p(0.3, -0.2, 0.1);
        p[a] = sign * m;
        pts.push_back(p);
      }
    for (double sign : {1.0, -1.0}) {
      pts.push_back({sign * m, sign * m, sign * m});
      pts.push_back({sign * m, -sign * m, sign * m});
    }
  }
  pts.push_back({3e38, -1e30, 6e36});
  pts.push_back({-1e33, 3e38, -3e38});
  return pts;
}

}  // namespace

TEST_CASE("every kind with extreme field values is finite at far points (1e30 to 3e38) in float double and the shader") {
  const std::vector<glm::dvec3> pts = far_points();
  std::size_t scenes = 0;
  for (const auto& k : catalogue()) {
    for (int variant = 0; variant < variant_count(k); ++variant) {
      const nlohmann::json sample = sample_scene(k, variant);
      std::vector<nlohmann::json> cases = {sample};
      if (variant == 0)
        for (const auto& f : k.fields) {
          if (f.type != FieldType::Float && f.type != FieldType::Vec3) continue;
          for (double v : {f.range.min, f.range.max})
            if (std::isfinite(v) && !(f.range.min_open && v == f.range.min) && loads(with_field(sample, f, v)))
              cases.push_back(with_field(sample, f, v));
        }
      for (const auto& scene : cases) {
        INFO(scene["root"].dump());
        Values v = evaluate_all(scene.dump(), pts);
        const std::vector<double> unoptimized = float_distances(lower_scene(scene_from(scene.dump())), pts);
        for (std::size_t i = 0; i < pts.size(); ++i) {
          INFO("at (" << pts[i].x << ", " << pts[i].y << ", " << pts[i].z << "): f64 " << v.f64[i] << " f32 " << v.f32[i]
                      << " unoptimized f32 " << unoptimized[i] << " shader " << v.shader[i]);
          CHECK(std::isfinite(v.f64[i]));
          CHECK(std::isfinite(v.f32[i]));
          CHECK(std::isfinite(unoptimized[i]));
          CHECK(std::isfinite(v.shader[i]));
        }
        ++scenes;
      }
    }
  }
  CHECK(scenes > 2 * catalogue().size());  // the extremes were walked, not only the samples
}

// Issue 26: a unit sphere and a box translated by (2, 0, 0), together translated by (1e4, -1e4, 1e4),
// failed sdfc check at 5000 points: 366 outside, worst 2.2e-4 against 1.5e-5. The check's points were
// not floats: GCC 12.2 at -O2 vectorized the rounding of each coordinate into a copy of x and y, so
// the reference read p and every float side float(p), 3.8e-4 away in y, and the budget's rounding
// term read 0 for the same reason (check/tolerance.h, float_point).
namespace {
// Whether x is exactly a float, by its mantissa's bits rather than by a round trip through float
// (the very conversion that was miscompiled).
bool is_float(double x) {
  int e = 0;
  double m = std::ldexp(std::frexp(x, &e), 24);
  return x == 0.0 || (std::fabs(x) <= 3.4028234663852886e38 && e >= -125 && m == std::trunc(m));
}
}  // namespace

TEST_CASE("a union translated by 1e4 passes the check: its points are floats and the budget counts rounding") {
  const char* json = R"({"version": 1,
      "render": {"camera": {"position": [10000, -10000, 10008], "target": [10000, -10000, 10000]}},
      "root": {"op": "translate", "offset": [10000, -10000, 10000], "child": {"op": "union", "children": [
        {"op": "sphere", "radius": 1}, {"op": "translate", "offset": [2, 0, 0], "child": {"op": "box", "half_size": 0.5}}]}}})";
  Scene s = scene_from(json);
  Module m = optimize(lower_scene(s));
  PointSet pts = check_points(m, 5000, 1);
  std::size_t not_float = 0;
  for (const auto& p : pts.points) not_float += !is_float(p.x) || !is_float(p.y) || !is_float(p.z);
  CHECK(not_float == 0);
  gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
  INFO(r.shader.summary() << "\n" << r.float_interpreter.summary() << "\n" << r.unoptimized.summary());
  CHECK(r.ok());
  CHECK(r.unoptimized.unresolvable == 0);  // every point compared
  // A point 3e-4 off the float grid in y (ulp there 2^-10): the float side reads y = -10000, and the
  // budget holds the field's change over that step, 3e-4 for this 1-Lipschitz field, beyond the rest.
  TolerancePolicy policy = tolerance_policy(m);
  const glm::dvec3 on(9999.0, -10000.0, 10000.0), off(9999.0, -10000.0003, 10000.0);
  CHECK(policy.budget(off, 0.0) - policy.budget(on, 0.0) >= 3e-4 * 0.999);
}

// Issue 26, found by the far graphs (sdfc fuzz, seed 5037): llvmpipe folded a translate's offset
// into the child's constants, (p - o) - c as p - (o + c), rounding them at 5000: a capped torus was
// 1.5e-4 off at the end of its arc, 18 times its budget. The translate's point is `precise` now.
TEST_CASE("a translate's offset is not folded into its child's constants by the shader compiler") {
  const char* json = R"({"version": 1, "root": {"op": "translate", "offset": [1, 0, 5000],
      "child": {"op": "capped_torus", "angle": 1, "major_radius": 1, "minor_radius": 0}}})";
  Scene s = scene_from(json);
  Module m = optimize(lower_scene(s));
  gl::ShaderCheck r = gl::check_scene(gl_context(), s, check_points(m, 2000, 1).points);
  INFO(r.shader.summary());
  CHECK(r.ok());
  CHECK(r.shader.unresolvable == 0);  // every point compared
}

TEST_CASE("some random graphs are placed far from the origin") {
  std::size_t far = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    nlohmann::json scene = random_scene(seed);
    const auto& root = scene["root"];
    if (root.is_object() && root["op"] == "translate" && root["offset"].is_array()) {
      double largest = 0;
      for (const auto& c : root["offset"]) largest = std::max(largest, c.is_number() ? std::fabs(c.get<double>()) : 0.0);
      far += largest > 100;
    }
  }
  CHECK(far >= 8);  // about 10% of the graphs that have a level to spare
}
