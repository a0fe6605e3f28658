// Each pass: the IR before and after, and the field unchanged on probe points.
#include <catch2/catch.hpp>

#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

Module lowered(const std::string& json) { return lower_scene(scene_from(json)); }

std::string ir(const Module& m) { return print_module(m, false); }

// Folding computes constants in double and rounds once to float; the unoptimized float evaluator
// rounds at each step. Merged transforms reassociate (p - a) - b into p - (a + b). Both differ by a
// few float ulps of the coordinates involved: 1e-5 relative to max(1, |d|) covers them with margin
// for the probe range |p| <= 4 (float ulp at 4 is 4.8e-7).
constexpr double kFloatTolerance = 1e-5;

void check_same_field(const Module& a, const Module& b) {
  auto points = probe_points(7, 2000, 4.0);
  CHECK(max_field_difference<float>(a, b, points) <= kFloatTolerance);
  CHECK(max_field_difference<double>(a, b, points) <= 1e-12);
}

}  // namespace

TEST_CASE("constant folding folds value nodes whose operands are constant") {
  Module m = lowered(R"({"version": 1, "root": {"op": "rotate", "axis": [0, 0, 2], "angle": 90,
      "child": {"op": "plane", "normal": [0, 3, 4], "offset": 0.5}}})");
  CHECK(ir(m).find("rotation_axis_angle") != std::string::npos);
  CHECK(ir(m).find("normalize") != std::string::npos);
  Module f = constant_fold(m);
  CHECK(ir(f).find("rotation_axis_angle") == std::string::npos);
  CHECK(ir(f).find("normalize") == std::string::npos);
  CHECK(ir(f).find("const vec3 (0, 0.6, 0.8)") != std::string::npos);
  // A quarter turn is exact: no 6e-17 where a 0 belongs.
  CHECK(ir(f).find("const mat3 (0, -1, 0, 1, 0, 0, 0, 0, 1)") != std::string::npos);
  check_same_field(m, f);
}

TEST_CASE("constant folding leaves values that depend on uniforms") {
  Module m = lowered(R"({"version": 1, "params": {"a": {"type": "float", "default": 30}},
      "root": {"op": "rotate", "axis": [0, 1, 0], "angle": {"param": "a"}, "child": {"op": "box", "half_size": 1}}})");
  Module f = constant_fold(m);
  CHECK(ir(f).find("rotation_axis_angle mat3") != std::string::npos);
  check_same_field(m, f);
}

TEST_CASE("simplify removes identity transforms and folds that do nothing") {
  Module m = lowered(R"({"version": 1, "root": {"op": "translate", "offset": [0, 0, 0], "child":
      {"op": "scale", "factor": 1, "child": {"op": "round", "radius": 0, "child":
      {"op": "rotate", "euler": [0, 0, 0], "child": {"op": "repeat", "period": [0, 0, 0], "child":
      {"op": "repeat_finite", "period": [2, 2, 2], "count": [1, 1, 1], "child": {"op": "sphere", "radius": 1}}}}}}}})");
  Module o = optimize(m);
  CHECK(ir(o) == "%0 = const float (1)\n%1 = sphere radius=%0\nroot = %1\n");
  check_same_field(m, o);
}

TEST_CASE("simplify merges translations and rotations and scales and rounds") {
  Module m = lowered(R"({"version": 1, "root":
      {"op": "translate", "offset": [1, 0, 0], "child": {"op": "translate", "offset": [0, 2, 0], "child":
      {"op": "rotate", "axis": [0, 1, 0], "angle": 30, "child": {"op": "rotate", "axis": [1, 0, 0], "angle": 45, "child":
      {"op": "scale", "factor": 2, "child": {"op": "scale", "factor": 0.25, "child":
      {"op": "round", "radius": 0.1, "child": {"op": "round", "radius": 0.2, "child": {"op": "box", "half_size": [1, 0.5, 0.25]}}}}}}}}}})");
  Module o = optimize(m);
  std::string text = ir(o);
  CHECK(text.find("const vec3 (1, 2, 0)") != std::string::npos);
  CHECK(text.find("const float (0.5)") != std::string::npos);  // 2 * 0.25
  CHECK(o.shape_count() == 5);  // translate, rotate, scale, round, box
  check_same_field(m, o);
}

TEST_CASE("translations that cancel disappear after folding") {
  Module m = lowered(R"({"version": 1, "root": {"op": "translate", "offset": [1, -2, 0.5], "child":
      {"op": "translate", "offset": [-1, 2, -0.5], "child": {"op": "sphere", "radius": 1}}}})");
  Module o = optimize(m);
  CHECK(o.shape_count() == 1);
  check_same_field(m, o);
}

TEST_CASE("smooth blends with k <= 0 become the hard operation") {
  for (const char* kind : {"smooth_union", "smooth_intersection", "smooth_subtraction"}) {
    for (const char* k : {"0", "-1", "-1e-30"}) {
      Module m = lowered(std::string(R"({"version": 1, "root": {"op": ")") + kind + R"(", "k": )" + k +
                         R"(, "kernel": "exponential", "children": [{"op": "sphere", "radius": 1},
                          {"op": "translate", "offset": [1, 0, 0], "child": {"op": "box", "half_size": 0.7}}]}})");
      Module o = optimize(m);
      std::string hard = std::string(kind).substr(7);
      INFO(kind << " k=" << k);
      CHECK(kind_info(o.node(o.root).kind()).op == hard);
      check_same_field(m, o);
    }
  }
  Module kept = optimize(lowered(R"({"version": 1, "root": {"op": "smooth_union", "k": 0.1,
      "children": [{"op": "sphere", "radius": 1}, {"op": "box", "half_size": 0.7}]}})"));
  CHECK(kept.node(kept.root).kind() == KindId::SmoothUnion);
}

TEST_CASE("unions flatten and drop repeated children and a single child stands alone") {
  Module m = lowered(R"({"version": 1, "nodes": {"a": {"op": "sphere", "radius": 1}, "b": {"op": "box", "half_size": 1}},
      "root": {"op": "union", "children": ["a", {"op": "union", "children": ["b", "a", {"op": "intersection", "children": ["b"]}]}]}})");
  Module o = optimize(m);
  REQUIRE(o.node(o.root).kind() == KindId::Union);
  CHECK(o.node(o.root).kids.size() == 2);
  check_same_field(m, o);
  Module single = optimize(lowered(R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1}]}})"));
  CHECK(single.node(single.root).kind() == KindId::Sphere);
}

TEST_CASE("subtraction drops repeated subtrahends but never the base") {
  Module m = lowered(R"({"version": 1, "nodes": {"a": {"op": "sphere", "radius": 1}, "b": {"op": "box", "half_size": 0.5}},
      "root": {"op": "subtraction", "children": ["a", "b", "b", "a"]}})");
  Module o = optimize(m);
  CHECK(o.node(o.root).kids.size() == 3);  // a - b - a: subtracting a from itself is not a no-op
  check_same_field(m, o);
}

TEST_CASE("mirroring twice the same way is mirroring once") {
  Module m = lowered(R"({"version": 1, "root": {"op": "mirror", "axes": "x", "offset": [0.5, 0, 0], "child":
      {"op": "mirror", "axes": "x", "offset": [0.5, 0, 0], "child": {"op": "translate", "offset": [1, 0.2, 0], "child": {"op": "sphere", "radius": 0.3}}}}})");
  Module o = optimize(m);
  CHECK(o.shape_count() == 3);
  check_same_field(m, o);
}

TEST_CASE("dead-node elimination keeps exactly what the root reaches") {
  Module m = lowered(R"({"version": 1, "nodes": {"unused": {"op": "torus", "major_radius": 1, "minor_radius": 0.2}},
      "root": {"op": "sphere", "radius": 1}})");
  CHECK(m.size() == 2);  // unreferenced named nodes are not even lowered
  Module folded = constant_fold(lowered(R"({"version": 1, "root": {"op": "rotate", "axis": [0, 1, 0], "angle": 10,
      "child": {"op": "sphere", "radius": 1}}})"));
  std::size_t before = folded.size();
  Module d = eliminate_dead_nodes(folded);
  CHECK(d.size() == before - 2);  // the axis and the angle the folded rotation no longer needs
  CHECK(ir(d).find("rotation_axis_angle") == std::string::npos);
  check_same_field(folded, d);
}

TEST_CASE("optimization keeps every node kind's field in float and double") {
  for (const auto& kind : catalogue()) {
    for (int v = 0; v < variant_count(kind); ++v) {
      INFO(kind.op << " variant " << v);
      Module m = lower_scene(scene_from(sample_scene(kind, v).dump()));
      Module o = optimize(m);
      check_same_field(m, o);
    }
  }
}

TEST_CASE("pass statistics come from every pass") {
  std::vector<PassStats> stats;
  optimize(lowered(R"({"version": 1, "root": {"op": "scale", "factor": 1, "child": {"op": "sphere", "radius": 1}}})"), &stats);
  REQUIRE(stats.size() >= 3);
  CHECK(stats[0].pass == "constant-fold");
  CHECK(stats[1].pass == "simplify");
  CHECK(stats[1].shapes_after == 1);
  CHECK(stats[2].pass == "dead-nodes");
  CHECK(stats[2].nodes_after == 2);
}
