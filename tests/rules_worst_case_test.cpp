// Every bounds rule and Lipschitz factor held at its own worst case: the point (and the param values)
// where the rule is tightest, derived from the kind's formula, not sampled. Each probe asserts that
// the rule holds there (value >= growth * distance to the box; gradient norm <= the factor) and that
// it is tight there (value / (growth * distance) <= the probe's stated factor; factor / gradient
// norm <= the case's), so a rule made smaller or larger by a mistake is noticed where it matters.
// Sampling alone missed such a mistake: a displace's box grown by |amplitude| instead of
// |amplitude| / growth passed the 60 random points per node of tests/bounds_test.cpp, as the
// violation needs a point where the child reads growth x distance and the sines' product is -1.
//
// Mutations each applied to the rule, the suites run, and the rule reverted (2026-12-20, on
// 5774486, with the sampling suites as committed beside this file). Each failed this suite in the
// case named; "sampling" marks those that the ascent of tests/bounds_test.cpp or
// tests/lipschitz_test.cpp also caught (the Lipschitz suite's fixed factors of the examples and
// the deformations, which it compares exactly, caught the factor ones too):
//  - displace's box grown by |amplitude|, not |amplitude| / growth: "displace over an ellipsoid"
//    and "... with a negative amplitude" (sampling: displace over a child of growth 1/4, ascended);
//  - displace's box grown by the amplitude's largest value, not its magnitude: "displace with a
//    negative amplitude";
//  - round's and onion's box grown by the offset, not offset / growth: "round over an ellipsoid",
//    "onion over an ellipsoid" (sampling: round over a child of growth 1/4, and a random graph);
//  - smooth_union's box not grown by the reach: "smooth_union quadratic", "... cubic", "...
//    exponential" (sampling: a random graph, ascended);
//  - smooth_union's reach not divided by growth: "smooth_union of an ellipsoid with itself";
//  - smooth instances' reach not divided by growth: "smooth instances of an ellipsoid";
//  - tri_prism's growth 0.45, above its slowest rise 1 / sqrt(5) = 0.447: "tri_prism at its corner"
//    (sampling: the kind's own sample and a random graph, both ascended to x = 0 near the corner);
//  - hex_prism's circumradius factor 1.16 (a looser box): "hex_prism at its vertex" (tightness);
//  - twist's box the square of its child's larger half size, not its corners' radius: "twist";
//  - twist's and bend's factor (one rule) without the + 1: "twist at its rim", "bend at its rim"
//    and both "... over a stretch at its rim";
//  - stretch's factor max(factor), not max / min: "stretch along its smallest factor" and every
//    case over the stretch (sampling: every kind's and random graphs' gradient norms);
//  - displace's factor with the amplitude's largest value, not its magnitude: "displace with a
//    negative amplitude".
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;
// How far outside the box the probes lie: small against the shapes (sizes 0.2 to 4), so that a box
// loose by 1% of its size shows as a ratio of 1.2 or more.
constexpr double kOut = 0.05;
// The tightness allowed at a probe where the rule is exact in real arithmetic: the evaluator is
// double, so the ratio is 1 within 1e-12 or so; 1e-5 also covers the rounded constants in the rules
// (hex_prism's circumradius factor 1.1547006 is 6e-8 above 2 / sqrt(3): 1.2e-6 of kOut).
constexpr double kExact = 1 + 1e-5;

Module compiled(const json& root, const json& params = json::object()) {
  json scene = {{"version", 1}, {"params", params}, {"root", root}};
  return optimize(lower_graph(scene_from(scene.dump())));
}

// Param values by name, as the evaluator takes them (index order is the module's).
using ParamValues = std::map<std::string, std::vector<double>>;
std::vector<std::vector<double>> overrides(const Module& m, const ParamValues& values) {
  std::vector<std::vector<double>> out(m.params.size());
  for (std::size_t i = 0; i < m.params.size(); ++i) {
    auto it = values.find(m.params[i].name);
    if (it != values.end()) out[i] = it->second;
  }
  return out;
}

json j(const char* text) { return json::parse(text); }

struct Probe {
  glm::dvec3 p;
  double tight = kExact;  // value / (growth * distance) is at most this here
};

struct BoundsCase {
  std::string name;
  json root;
  std::vector<Probe> probes;
  json params = json::object();
  ParamValues at = {};  // the params' values at the worst case
};

// The ellipsoid [1, 4, 1] grows at 1/4 of the distance, and exactly so on its long axis: at
// (0, 4 + D, 0) its value is D / 4. The children of growth below 1 below take it.
const char* kLongEllipsoid = R"({"op": "ellipsoid", "radii": [1, 4, 1]})";

std::vector<BoundsCase> primitive_cases() {
  const double d = kOut;
  const double r5 = std::sqrt(5.0);
  return {
      {"sphere", j(R"({"op": "sphere", "radius": 1.5})"), {{{1.5 + d, 0, 0}}, {{0, -1.5 - d, 0}}, {{0, 0, 1.5 + d}}}},
      {"box", j(R"({"op": "box", "half_size": [1, 2, 0.5]})"), {{{1 + d, 0.3, 0.1}}, {{0.2, -2 - d, 0}}, {{0, 0, 0.5 + d}}}},
      {"round_box", j(R"({"op": "round_box", "half_size": [1, 2, 0.5], "radius": 0.3})"),
       {{{1 + d, 0, 0}}, {{0, 2 + d, 0}}, {{0, 0, -0.5 - d}}}},
      // Each face touches a bar: x = 1 at the bar along z (x, y = 1, 2), and so on.
      {"box_frame", j(R"({"op": "box_frame", "half_size": [1, 2, 0.5], "thickness": 0.1})"),
       {{{1 + d, 2, 0}}, {{1, 2 + d, 0}}, {{1, 0, 0.5 + d}}}},
      {"torus", j(R"({"op": "torus", "major_radius": 2, "minor_radius": 0.5})"),
       {{{2.5 + d, 0, 0}}, {{0, 0, -2.5 - d}}, {{2, 0.5 + d, 0}}}},
      // An arc of 120 degrees to either side of +z reaches +x and +z.
      {"capped_torus", j(R"({"op": "capped_torus", "major_radius": 2, "minor_radius": 0.5, "angle": 120})"),
       {{{0, 0, 2.5 + d}}, {{2.5 + d, 0, 0}}, {{0, 0.5 + d, 2}}}},
      {"link", j(R"({"op": "link", "half_length": 1, "major_radius": 0.8, "minor_radius": 0.2})"),
       {{{1 + d, 0, 0}}, {{0, 2 + d, 0}}, {{0.8, 0, 0.2 + d}}}},
      // Each side of the hull is an end's ball: beyond it along the axis the end is nearest.
      {"capsule", j(R"({"op": "capsule", "a": [0, -1, 0], "b": [1, 1, 0.5], "radius": 0.3})"),
       {{{-0.3 - d, -1, 0}}, {{1.3 + d, 1, 0.5}}, {{0, -1.3 - d, 0}}, {{1, 1, 0.8 + d}}, {{0, -1, -0.3 - d}}}},
      {"capped_cylinder", j(R"({"op": "capped_cylinder", "half_height": 1, "radius": 0.5})"),
       {{{0.5 + d, 0.2, 0}}, {{0, 1 + d, 0.1}}}},
      {"rounded_cylinder", j(R"({"op": "rounded_cylinder", "half_height": 1, "radius": 0.5, "rounding": 0.1})"),
       {{{0.5 + d, 0, 0}}, {{0, -1 - d, 0}}}},
      // Level with the larger rim, outwards: the rim is nearest (the side leans away).
      {"capped_cone", j(R"({"op": "capped_cone", "half_height": 1, "bottom_radius": 0.8, "top_radius": 0.3})"),
       {{{0.8 + d, -1, 0}}, {{0, 1 + d, 0}}, {{0, -1 - d, 0}}}},
      {"capped_cone wider at the top", j(R"({"op": "capped_cone", "half_height": 1, "bottom_radius": 0.2, "top_radius": 0.7})"),
       {{{0, 1, 0.7 + d}}}},
      {"plane facing +y", j(R"({"op": "plane", "normal": [0, 2, 0], "offset": -1})"), {{{3, -1 + d, -7}}}},
      {"plane facing -x", j(R"({"op": "plane", "normal": [-1, 0, 0], "offset": 0.5})"), {{{-0.5 - d, 2, 0}}}},
      // growth 1/4: exact on the long axis, 4 and 2 times the need on the others.
      {"ellipsoid", j(R"({"op": "ellipsoid", "radii": [1, 4, 2]})"),
       {{{0, 4 + d, 0}}, {{1 + d, 0, 0}, 4 * kExact}, {{0, 0, -2 - d}, 2 * kExact}}},
      {"octahedron", j(R"({"op": "octahedron", "size": 1.2})"), {{{1.2 + d, 0, 0}}, {{0, 0, -1.2 - d}}}},
      // The hexagon has a vertex on x (at 2 / sqrt(3)) and a side facing z (at 1): the box is the
      // circumradius on both, loose by 0.1547 on z; the octagon faces both axes with a side.
      {"hex_prism at its vertex", j(R"({"op": "hex_prism", "radius": 1, "half_height": 0.5})"),
       {{{2 / std::sqrt(3.0) + d, 0, 0}},
        {{0, 0.5 + d, 0}},
        {{0, 0, 2 / std::sqrt(3.0) + d}, (2 / std::sqrt(3.0) - 1 + d) / d * kExact}}},
      {"octagon_prism", j(R"({"op": "octagon_prism", "radius": 1, "half_height": 0.5})"),
       {{{0, -0.5 - d, 0}}, {{1.0823923 + d, 0, 0}, (1.0823923 - 1 + d) / d * kExact}}},
      // The largest plane value rises slowest from the vertex at +z and the cap: along
      // (0, sin a, cos a) with tan a = 1/2 it is t / sqrt(5) at distance t (tri_prism's bounds rule, kinds/prisms.cpp); growth
      // 0.44 leaves 1 / (0.44 sqrt(5)) = 1.0164 there.
      {"tri_prism at its corner", j(R"({"op": "tri_prism", "radius": 1, "half_height": 0.5})"),
       {{{0, 0.5 + d / r5, 1 + 2 * d / r5}, 1 / (0.44 * r5) * kExact}}},
      {"round_cone", j(R"({"op": "round_cone", "bottom_radius": 0.3, "top_radius": 0.5, "half_height": 1})"),
       {{{0, 1.5 + d, 0}}, {{0, -1.3 - d, 0}}, {{0.5 + d, 1, 0}}}},
      // The top ball holds the bottom one and reaches below it.
      {"round_cone whose top ball reaches past the bottom",
       j(R"({"op": "round_cone", "bottom_radius": 0.1, "top_radius": 3, "half_height": 1})"),
       {{{0, -2 - d, 0}}}},
      {"cut_sphere", j(R"({"op": "cut_sphere", "radius": 1, "cut_height": 0.3})"), {{{1 + d, 0, 0}}, {{0, -1 - d, 0}}}},
      {"cut_hollow_sphere", j(R"({"op": "cut_hollow_sphere", "radius": 1, "cut_height": 0.3, "thickness": 0.1})"),
       {{{1.1 + d, 0, 0}}, {{0, -1.1 - d, 0}}}},
      {"pyramid", j(R"({"op": "pyramid", "half_base": 1, "height": 2})"), {{{1 + d, -1, 0}}, {{0, 1 + d, 0}}, {{0, -1 - d, 0.2}}}},
      {"rhombus", j(R"({"op": "rhombus", "half_width": 1, "half_depth": 0.6, "half_height": 0.3, "radius": 0.1})"),
       {{{1.1 + d, 0, 0}}, {{0, 0, 0.7 + d}}, {{0, 0.3 + d, 0}}}},
      {"solid_angle", j(R"({"op": "solid_angle", "radius": 1, "angle": 120})"), {{{0, 1 + d, 0}}, {{1 + d, 0, 0}}}},
      {"infinite_cylinder", j(R"({"op": "infinite_cylinder", "radius": 0.7})"), {{{0.7 + d, 5, 0}}}},
      {"triangle", j(R"({"op": "triangle", "thickness": 0.1})"), {{{-0.6 - d, -0.5, 0}}, {{0, 0, 0.1 + d}}, {{0, 0.6 + d, 0}}}},
  };
}

// Two children that both read D at (1 + D, 0, 0): the blends dip most where their children agree.
json agreeing_pair(const std::string& op, double k, const char* kernel) {
  return {{"op", op}, {"k", k}, {"kernel", kernel},
          {"children", {j(R"({"op": "sphere", "radius": 1})"), j(R"({"op": "box", "half_size": 1})")}}};
}

std::vector<BoundsCase> combination_cases() {
  const double d = kOut;
  json three = agreeing_pair("smooth_union", 0.4, "exponential");
  three["children"].push_back(j(R"({"op": "capped_cylinder", "half_height": 1, "radius": 1})"));
  json self_blend = {{"op", "smooth_union"}, {"k", 0.4}, {"children", {j(kLongEllipsoid), j(kLongEllipsoid)}}};
  return {
      {"union", j(R"({"op": "union", "children": [{"op": "sphere", "radius": 1},
                     {"op": "translate", "offset": [3, 0, 0], "child": {"op": "box", "half_size": 0.5}}]})"),
       {{{-1 - d, 0, 0}}, {{3.5 + d, 0, 0}}, {{0, 1 + d, 0}}}},
      {"intersection", j(R"({"op": "intersection", "children": [{"op": "box", "half_size": 5}, {"op": "sphere", "radius": 1}]})"),
       {{{1 + d, 0, 0}}}},
      {"subtraction", j(R"({"op": "subtraction", "children": [{"op": "box", "half_size": 1}, {"op": "sphere", "radius": 0.5}]})"),
       {{{1 + d, 0.2, 0}}}},
      // Two children agreeing dip by the whole reach: k / 4, k / 6 and k log2(2) = k, so the hull
      // grown by it is met exactly.
      {"smooth_union quadratic", agreeing_pair("smooth_union", 0.4, "quadratic"), {{{1.1 + d, 0, 0}}}},
      {"smooth_union cubic", agreeing_pair("smooth_union", 0.6, "cubic"), {{{1.1 + d, 0, 0}}}},
      {"smooth_union exponential", agreeing_pair("smooth_union", 0.1, "exponential"), {{{1.1 + d, 0, 0}}}},
      // The exponential fold is the n-ary log-sum-exp: three agreeing children dip by k log2(3).
      {"smooth_union exponential of three", three, {{{1 + 0.4 * std::log2(3.0) + d, 0, 0}}}},
      // growth 1/4: the reach k / 4 = 0.1 grows the box by 0.4 along the long axis.
      {"smooth_union of an ellipsoid with itself", self_blend, {{{0, 4.4 + d, 0}}}},
      {"smooth_intersection", j(R"({"op": "smooth_intersection", "k": 0.4, "children": [{"op": "box", "half_size": 5},
                                   {"op": "sphere", "radius": 1}]})"),
       {{{0, 1 + d, 0}}}},
      {"smooth_subtraction", j(R"({"op": "smooth_subtraction", "k": 0.4, "children": [{"op": "box", "half_size": 1},
                                  {"op": "sphere", "radius": 0.3}]})"),
       {{{0, 0, 1 + d}}}},
      {"instances", j(R"({"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": 1}})"),
       {{{5 + d, 1, -2}}, {{-1 - d, 0, 0}}, {{4, 1, -3 - d}}},
       j(R"({"pts": {"type": "vec3_array", "static": true, "default": [[0, 0, 0], [4, 1, -2]]}})")},
      // Two copies in one place agree everywhere: the reach min(k, k / 4) = 0.1, over growth.
      {"smooth instances", j(R"({"op": "instances", "positions": "pts", "combine": "smooth_union", "k": 0.4,
                                 "child": {"op": "sphere", "radius": 1}})"),
       {{{1.1 + d, 0, 0}}}, j(R"({"pts": {"type": "vec3_array", "static": true, "default": [[0, 0, 0], [0, 0, 0]]}})")},
      {"smooth instances of an ellipsoid",
       {{"op", "instances"}, {"positions", "pts"}, {"combine", "smooth_union"}, {"k", 0.4}, {"child", j(kLongEllipsoid)}},
       {{{0, 4.4 + d, 0}}}, j(R"({"pts": {"type": "vec3_array", "static": true, "default": [[0, 0, 0], [0, 0, 0]]}})")},
  };
}

std::vector<BoundsCase> transform_cases() {
  const double d = kOut;
  // Rotated 30 degrees about z, the box [1, 0.5, 0.2] reaches farthest along +x at its corner
  // (1, -0.5): R (1, -0.5) = (cos 30 + sin 30 / 2, sin 30 - cos 30 / 2); e_x is in that corner's
  // normal cone, so the point beyond it along x is d from the box.
  const double c30 = std::cos(kPi / 6), s30 = std::sin(kPi / 6);
  // The twisted box [0.8, 1.5, 0.3] reaches its corners' radius where its slice has turned a corner
  // onto +x: at height atan2(0.3, 0.8) / (pi / 2) for 90 degrees per unit.
  const double rc = std::sqrt(0.8 * 0.8 + 0.3 * 0.3);
  const double twist_y = std::atan2(0.3, 0.8) / (kPi / 2);
  // bend turns the (x, y) plane by rate * x: the probe (X, 0, 0), X = rc + d, lands beyond a corner
  // of the box [0.3, 0.8, 0.2] when rate * X is that corner's angle, atan2(0.8, 0.3).
  const double bend_x = std::sqrt(0.3 * 0.3 + 0.8 * 0.8) + d;
  const double bend_rate = std::atan2(0.8, 0.3) * 180 / kPi / bend_x;
  json bend = {{"op", "bend"}, {"rate", bend_rate}, {"radius", 3}, {"child", j(R"({"op": "box", "half_size": [0.3, 0.8, 0.2]})")}};
  // displace over an ellipsoid moved to (pi/2, 0, pi/2), f = 1: on the line x = z = pi/2 the sines
  // of x and z are 1, and beyond the tip (y = 4) the ellipsoid reads (y - 4) / 4, a quarter of its
  // distance. At y = 3 pi / 2 the offset is -|a|; with a negative amplitude, at y = 5 pi / 2. The
  // box's top, 4 + |a| / growth, is met exactly there.
  json moved = {{"op", "translate"}, {"offset", {kPi / 2, 0, kPi / 2}}, {"child", j(kLongEllipsoid)}};
  auto displaced = [&](double a) { return json{{"op", "displace"}, {"amplitude", a}, {"frequency", 1}, {"child", moved}}; };
  return {
      {"translate", j(R"({"op": "translate", "offset": [1, 2, 3], "child": {"op": "sphere", "radius": 1}})"),
       {{{2 + d, 2, 3}}, {{1, 2, 2 - d}}}},
      {"translate by a param", j(R"({"op": "translate", "offset": {"param": "o"}, "child": {"op": "sphere", "radius": 1}})"),
       {{{2 + d, 2, 3}}}, j(R"({"o": {"type": "vec3", "default": [0, 0, 0], "min": [-1, -1, -1], "max": [1, 2, 3]}})"),
       {{"o", {1, 2, 3}}}},
      {"rotate", j(R"({"op": "rotate", "axis": [0, 0, 1], "angle": 30, "child": {"op": "box", "half_size": [1, 0.5, 0.2]}})"),
       {{{c30 + s30 / 2 + d, s30 - c30 / 2, 0}}}},
      // A param angle may turn the corner (1, -1, 0) onto +x: the cube around its ball, sqrt(2).
      {"rotate by a param",
       j(R"({"op": "rotate", "axis": [0, 0, 1], "angle": {"param": "a"}, "child": {"op": "box", "half_size": [1, 1, 0]}})"),
       {{{std::sqrt(2.0) + d, 0, 0}}}, j(R"({"a": {"type": "float", "default": 0, "min": -90, "max": 90}})"), {{"a", {45}}}},
      {"scale", j(R"({"op": "scale", "factor": 0.5, "child": {"op": "sphere", "radius": 1}})"), {{{0.5 + d, 0, 0}}}},
      {"scale by a param", j(R"({"op": "scale", "factor": {"param": "s"}, "child": {"op": "sphere", "radius": 1}})"),
       {{{2 + d, 0, 0}}}, j(R"({"s": {"type": "float", "default": 1, "min": 0.5, "max": 2}})"), {{"s", {2}}}},
      // max(factor) child(p / factor): exact along the largest factor's axis, 3 and 6 times the need
      // along the others.
      {"stretch", j(R"({"op": "stretch", "factor": [3, 1, 0.5], "child": {"op": "sphere", "radius": 1}})"),
       {{{3 + d, 0, 0}}, {{0, 1 + d, 0}, 3 * kExact}, {{0, 0, 0.5 + d}, 6 * kExact}}},
      {"stretch by a param", j(R"({"op": "stretch", "factor": [{"param": "s"}, 1, 1], "child": {"op": "sphere", "radius": 1}})"),
       {{{2 + d, 0, 0}}}, j(R"({"s": {"type": "float", "default": 1, "min": 0.5, "max": 2}})"), {{"s", {2}}}},
      // child / factor without a box of its own (as written; lowering gives it its child's): growth
      // the child's / factor, met on the child's surface's box.
      {"divide", j(R"({"op": "divide", "factor": 2, "child": {"op": "sphere", "radius": 1}})"), {{{1 + d, 0, 0}}}},
      // child - r and |child| - t with the child at growth 1/4: the box grows by 4 r on the long axis.
      {"round over an ellipsoid", {{"op", "round"}, {"radius", 0.2}, {"child", j(kLongEllipsoid)}}, {{{0, 4.8 + d, 0}}}},
      {"onion over an ellipsoid", {{"op", "onion"}, {"thickness", 0.2}, {"child", j(kLongEllipsoid)}}, {{{0, -4.8 - d, 0}}}},
      {"round by a param", j(R"({"op": "round", "radius": {"param": "r"}, "child": {"op": "sphere", "radius": 1}})"),
       {{{1.5 + d, 0, 0}}}, j(R"({"r": {"type": "float", "default": 0.1, "min": 0, "max": 0.5}})"), {{"r", {0.5}}}},
      {"displace over an ellipsoid", displaced(0.1), {{{kPi / 2, 1.5 * kPi, kPi / 2}}}},
      {"displace with a negative amplitude", displaced(-0.1), {{{kPi / 2, 2.5 * kPi, kPi / 2}}}},
      {"twist", {{"op", "twist"}, {"rate", 90}, {"radius", 3}, {"child", j(R"({"op": "box", "half_size": [0.8, 1.5, 0.3]})")}},
       {{{rc + d, twist_y, 0}}, {{rc + d, -twist_y, 0}}, {{0, 1.5 + d, 0}}}},
      {"bend", bend, {{{bend_x, 0, 0}}, {{0, 0, 0.2 + d}}}},
      {"mirror", j(R"({"op": "mirror", "axes": "x", "child": {"op": "translate", "offset": [1.5, 0, 0],
                      "child": {"op": "sphere", "radius": 1}}})"),
       {{{-2.5 - d, 0, 0}}, {{2.5 + d, 0, 0}}}},
      {"mirror of a child across the plane", j(R"({"op": "mirror", "axes": "x", "child": {"op": "translate", "offset": [0.5, 0, 0],
                                                 "child": {"op": "sphere", "radius": 1}}})"),
       {{{-1.5 - d, 0, 0}}}},
      // The smallest offset puts the image lowest: 2 o - 2.5.
      {"mirror at a param offset", j(R"({"op": "mirror", "axes": "x", "offset": [{"param": "o"}, 0, 0], "child": {"op": "translate",
                                         "offset": [2, 0, 0], "child": {"op": "sphere", "radius": 0.5}}})"),
       {{{-4.5 - d, 0, 0}}}, j(R"({"o": {"type": "float", "default": 0, "min": -1, "max": 1}})"), {{"o", {-1}}}},
      {"repeat", j(R"({"op": "repeat", "period": [2, 0, 0], "child": {"op": "sphere", "radius": 0.5}})"), {{{2, 0.5 + d, 0}}}},
      {"repeat_finite", j(R"({"op": "repeat_finite", "period": [2, 0, 0], "count": [3, 1, 1],
                             "child": {"op": "sphere", "radius": 0.5}})"),
       {{{2.5 + d, 0, 0}}, {{-2.5 - d, 0, 0}}}},
      {"repeat_finite of an even count", j(R"({"op": "repeat_finite", "period": [2, 0, 0], "count": [4, 1, 1],
                                              "child": {"op": "sphere", "radius": 0.5}})"),
       {{{3.5 + d, 0, 0}}}},
      {"color", j(R"({"op": "color", "color": [1, 0, 0], "child": {"op": "sphere", "radius": 1}})"), {{{1 + d, 0, 0}}}},
  };
}

void check_bounds_case(const BoundsCase& c) {
  Module m = compiled(c.root, c.params);
  Bounds b = scene_bounds(m);
  Evaluator<double> e(m, overrides(m, c.at), false);
  double size = 1;
  for (int a = 0; a < 3; ++a)
    for (double s : {b.lo[a], b.hi[a]})
      if (std::isfinite(s)) size = std::max(size, std::fabs(s));
  for (const Probe& pr : c.probes) {
    double dist = b.distance({pr.p.x, pr.p.y, pr.p.z});
    double value = e.distance_at(pr.p);
    double need = b.growth * dist;
    // As tests/bounds_test.cpp: 1e-9 relative to the magnitudes (double evaluation of exact rules).
    double tol = 1e-9 * (size + glm::length(pr.p));
    INFO(c.name << " at (" << pr.p.x << ", " << pr.p.y << ", " << pr.p.z << "): value " << value << ", growth " << b.growth
                << " x distance " << dist << " = " << need << "; box [" << b.lo[0] << ", " << b.lo[1] << ", " << b.lo[2]
                << "] to [" << b.hi[0] << ", " << b.hi[1] << ", " << b.hi[2] << "]");
    CHECK(value >= need - tol);
    // Tight: the probe is outside the box (a larger box could hold it) and the value is within the
    // stated factor of the need.
    CHECK(dist > 0);
    CHECK(value <= pr.tight * need + tol);
  }
}

}  // namespace

TEST_CASE("each primitive's box is met at its worst case") {
  for (const auto& c : primitive_cases()) check_bounds_case(c);
}

TEST_CASE("each combination's box is met at its worst case") {
  for (const auto& c : combination_cases()) check_bounds_case(c);
}

TEST_CASE("each transform's and fold's box is met at its worst case") {
  for (const auto& c : transform_cases()) check_bounds_case(c);
}

namespace {

struct LipschitzCase {
  std::string name;
  json root;
  glm::dvec3 p;     // where the gradient norm is largest
  double expected;  // the gradient norm there, derived
  double tight;     // the claimed factor / the gradient norm there is at most this
  json params = json::object();
  ParamValues at = {};
};

// stretch [3, 1, 0.5] of a ball: 3 |p / s|, whose gradient is 3 (u_x / 3, u_y, u_z / 0.5) for the
// unit u along p / s: largest, 6, on the z axis, and the factor max / min is 6.
const char* kHot = R"({"op": "stretch", "factor": [3, 1, 0.5], "child": {"op": "sphere", "radius": 1}})";

// The twist's Jacobian at (r, 0, 0) maps the child's gradient g to (g_x, g_y - x g_z, g_z), x = k r:
// on the (y, z) plane the matrix [[1, -x], [0, 1]], whose largest singular value is
// s = (x + sqrt(x^2 + 4)) / 2 (below 1 + x, the rule's bound), for g along its right singular vector
// (x, 1 - s^2) / norm. Just past the radius the pull adds the radial e_x, orthogonal to the rest
// (the pull onto the disc drops the radial part of the child's gradient): the gradient norm there
// is sqrt((L s)^2 + 1) for a child of gradient norm L, which the rule (L (1 + x) + 1) must cover.
// A small x makes the + 1 matter: without it, 1 + x < sqrt(s^2 + 1) for x below about 0.5.
double twist_sigma(double x) { return (x + std::sqrt(x * x + 4)) / 2; }
json twist_plane(double rate_degrees, double radius, double stretch) {
  double x = rate_degrees * kPi / 180 * radius, s = twist_sigma(x);
  json plane = {{"op", "plane"}, {"normal", {0, x, 1 - s * s}}};
  json child = stretch == 1 ? plane : json{{"op", "stretch"}, {"factor", {1, 1 / stretch, 1 / stretch}}, {"child", plane}};
  return {{"op", "twist"}, {"rate", rate_degrees}, {"radius", radius}, {"child", child}};
}
// The bend turns the (x, y) plane by k x: at (0, r, 0) the x derivative of the turned point's x is
// 1 + k r (the rule's bound, met), and just past the radius (radially: y) the pull adds e_y: for a
// plane child of normal x (stretched by `stretch` along x: gradient norm `stretch`) the norm is
// sqrt((stretch (1 + k r))^2 + 1).
json bend_plane(double rate_degrees, double radius, double stretch) {
  json plane = j(R"({"op": "plane", "normal": [1, 0, 0]})");
  json child = stretch == 1 ? plane : json{{"op", "stretch"}, {"factor", {1 / stretch, 1, 1}}, {"child", plane}};
  return {{"op", "bend"}, {"rate", rate_degrees}, {"radius", radius}, {"child", child}};
}

std::vector<LipschitzCase> lipschitz_cases() {
  const double eps = 1e-9;  // just past a turn's radius: the gradient there is within 1e-9 of its limit
  const double tx = 10 * kPi / 180, bx = 45 * kPi / 180 * 2;
  const double ts = twist_sigma(tx);
  const double exact = 1 + 1e-9;
  json hot = j(kHot);
  auto wrap = [&](const std::string& head, const std::string& tail) { return json::parse(head + kHot + tail); };
  // The factor-1 kinds pass the child's worst gradient through: each over the stretch above, at the
  // point that maps to the stretch's (0, 0, 1).
  return {
      {"stretch along its smallest factor", hot, {0, 0, 1}, 6, exact},
      // The children's factor over the divide's: the stretch's 6 at its hot point, halved.
      {"divide of a stretch", {{"op", "divide"}, {"factor", 2}, {"child", hot}}, {0, 0, 1}, 3, exact},
      // Over the param's whole range the rule takes max / min = 2 / 0.5, but no one value of s
      // reaches it: the worst, s = 2 or 0.5, has max / min = 2 (the rule is loose by 2 here).
      {"stretch by a param", j(R"({"op": "stretch", "factor": [{"param": "s"}, 1, 1], "child": {"op": "sphere", "radius": 1}})"),
       {0, 0, 2}, 2, 2 * exact, j(R"({"s": {"type": "float", "default": 1, "min": 0.5, "max": 2}})"), {{"s", {2}}}},
      // child + a sin(f x) sin(f y) sin(f z): at (0, pi / 2f, pi / 2f) the offset's gradient is
      // a f e_x, along a plane child's normal: 1 + a f. A negative amplitude: at x = pi / f.
      {"displace", j(R"({"op": "displace", "amplitude": 0.2, "frequency": 6, "child": {"op": "plane", "normal": [1, 0, 0]}})"),
       {0, kPi / 12, kPi / 12}, 2.2, exact},
      {"displace with a negative amplitude",
       j(R"({"op": "displace", "amplitude": {"param": "a"}, "frequency": 4, "child": {"op": "plane", "normal": [1, 0, 0]}})"),
       {kPi / 4, kPi / 8, kPi / 8}, 2.2, exact, j(R"({"a": {"type": "float", "default": -0.3, "min": -0.3, "max": 0.2}})"), {}},
      {"displace over a stretch", j(R"({"op": "displace", "amplitude": 0.1, "frequency": 4,
                                      "child": {"op": "stretch", "factor": [0.5, 1, 1], "child": {"op": "plane", "normal": [1, 0, 0]}}})"),
       {0, kPi / 8, kPi / 8}, 2.4, exact},
      {"twist at its rim", twist_plane(10, 1, 1), {1 + eps, 0, 0}, std::sqrt(ts * ts + 1), (2 + tx) / std::sqrt(ts * ts + 1) * exact},
      {"twist over a stretch at its rim", twist_plane(10, 1, 2), {1 + eps, 0, 0}, std::sqrt(4 * ts * ts + 1),
       (2 * (1 + tx) + 1) / std::sqrt(4 * ts * ts + 1) * exact},
      {"bend within its radius", bend_plane(45, 2, 1), {0, 2 - eps, 0}, 1 + bx, (2 + bx) / (1 + bx) * exact},
      {"bend at its rim", bend_plane(45, 2, 1), {0, 2 + eps, 0}, std::sqrt((1 + bx) * (1 + bx) + 1),
       (2 + bx) / std::sqrt((1 + bx) * (1 + bx) + 1) * exact},
      {"bend over a stretch at its rim", bend_plane(45, 2, 2), {0, 2 + eps, 0}, std::sqrt(4 * (1 + bx) * (1 + bx) + 1),
       (2 * (1 + bx) + 1) / std::sqrt(4 * (1 + bx) * (1 + bx) + 1) * exact},
      // (|p / r| - 1) min(r): its gradient min(r) |p / r^2| / |p / r| is 1 on the smallest axis.
      {"ellipsoid", j(R"({"op": "ellipsoid", "radii": [1, 4, 2]})"), {2, 0, 0}, 1, exact},
      // The other bounds among the primitives: the largest of planes' distances, and |length - r| - t.
      {"tri_prism", j(R"({"op": "tri_prism", "radius": 1, "half_height": 0.5})"), {0, 0, -2}, 1, exact},
      {"cut_hollow_sphere", j(R"({"op": "cut_hollow_sphere", "radius": 1, "cut_height": 0.3, "thickness": 0.1})"), {2, 0, 0}, 1, exact},
      {"translate", wrap(R"({"op": "translate", "offset": [1, 2, 3], "child": )", "}"), {1, 2, 4}, 6, exact},
      {"rotate", wrap(R"({"op": "rotate", "axis": [1, 0, 0], "angle": 90, "child": )", "}"), {0, -1, 0}, 6, exact},
      {"scale", wrap(R"({"op": "scale", "factor": 0.5, "child": )", "}"), {0, 0, 0.5}, 6, exact},
      {"round", wrap(R"({"op": "round", "radius": 0.1, "child": )", "}"), {0, 0, 1}, 6, exact},
      {"onion", wrap(R"({"op": "onion", "thickness": 0.1, "child": )", "}"), {0, 0, 1}, 6, exact},
      {"mirror", wrap(R"({"op": "mirror", "axes": "z", "offset": [0, 0, -1], "child": )", "}"), {0, 0, -3}, 6, exact},
      {"repeat", wrap(R"({"op": "repeat", "period": [8, 0, 0], "child": )", "}"), {8, 0, 1}, 6, exact},
      {"repeat_finite", wrap(R"({"op": "repeat_finite", "period": [8, 0, 0], "count": [3, 1, 1], "child": )", "}"), {-8, 0, 1}, 6, exact},
      {"union", wrap(R"({"op": "union", "children": [{"op": "translate", "offset": [20, 0, 0], "child": {"op": "sphere", "radius": 1}}, )", "]}"),
       {0, 0, 1}, 6, exact},
      {"intersection", wrap(R"({"op": "intersection", "children": [{"op": "box", "half_size": 10}, )", "]}"), {0, 0, 1}, 6, exact},
      {"subtraction", wrap(R"({"op": "subtraction", "children": [)", R"(, {"op": "sphere", "radius": 0.1}]})"), {0, 0, 1}, 6, exact},
      // Within the blend both children's gradients are 6 e_z: the weights sum to 1.
      {"smooth_union within its blend",
       wrap(R"({"op": "smooth_union", "k": 1, "children": [{"op": "translate", "offset": [0, 0, 0.1], "child": )",
            std::string("}, ") + kHot + "]}"),
       {0, 0, 1}, 6, exact},
      {"smooth_intersection", wrap(R"({"op": "smooth_intersection", "k": 0.5, "children": [{"op": "box", "half_size": 10}, )", "]}"),
       {0, 0, 1}, 6, exact},
      {"smooth_subtraction", wrap(R"({"op": "smooth_subtraction", "k": 0.5, "children": [)", R"(, {"op": "sphere", "radius": 0.1}]})"),
       {0, 0, 1}, 6, exact},
      {"instances", wrap(R"({"op": "instances", "positions": "pts", "child": )", "}"), {10, 0, 1}, 6, exact,
       j(R"({"pts": {"type": "vec3_array", "static": true, "default": [[0, 0, 0], [10, 0, 0]]}})")},
      {"color", wrap(R"({"op": "color", "color": [1, 0, 0], "child": )", "}"), {0, 0, 1}, 6, exact},
  };
}

}  // namespace

TEST_CASE("each Lipschitz factor holds and is met at its worst case") {
  for (const auto& c : lipschitz_cases()) {
    Module m = compiled(c.root, c.params);
    double bound = scene_lipschitz(m);
    Evaluator<Dual<double>> e(m, overrides(m, c.at), false);
    double seen = glm::length(gradient_at(e, c.p).gradient);
    INFO(c.name << " at (" << c.p.x << ", " << c.p.y << ", " << c.p.z << "): claimed " << bound << ", gradient norm " << seen
                << ", derived " << c.expected);
    // The dual-number gradient is exact up to double rounding (1e-9 relative); the derived norm is
    // the limit at the rim, reached within 1e-9 there.
    CHECK(seen == Approx(c.expected).epsilon(1e-8));
    CHECK(seen <= bound * (1 + 1e-9));
    CHECK(bound <= c.tight * seen);
  }
}

TEST_CASE("every kind has a bounds worst case and every kind but the exact primitives a Lipschitz one") {
  // A kind added to the catalogue gets its cases here (the op at the root of a case is the kind).
  std::set<std::string> bounded, lipschitz;
  for (const auto& cases : {primitive_cases(), combination_cases(), transform_cases()})
    for (const auto& c : cases) bounded.insert(c.root["op"].get<std::string>());
  for (const auto& c : lipschitz_cases()) lipschitz.insert(c.root["op"].get<std::string>());
  for (const auto& kind : catalogue()) {
    if (kind.category == Category::Iterate) continue;  // expanded before bounds and factors
    INFO(kind.op);
    CHECK(bounded.count(kind.op) == 1);
    if (kind.category != Category::Primitive || kind.exactness != Exactness::Exact) CHECK(lipschitz.count(kind.op) == 1);
  }
}
