// Colour (spec/nodes.md, "Colour"): the format's colour members and their errors, the colour rules
// on the CPU (which surface decides, how blends mix, what paints over what), and the code: a
// colour function only for scenes with colour, and sceneSDF the same with or without colours.
// The shader's colours against these are in differential_test.cpp and render_test.cpp.
#include <catch2/catch.hpp>

#include "support/test_util.h"
#include "kinds/common.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

// Colours are exact here: the rules pick or mix given colours, so in double the only error is the
// mix's own rounding, far below 1e-12 for components in [0, 1].
constexpr double kExact = 1e-12;

json scene_of(json root, json params = json::object()) {
  json s = {{"version", 1}, {"root", std::move(root)}};
  if (!params.empty()) s["params"] = std::move(params);
  return s;
}

json sphere(double r, json at, json colour = nullptr) {
  json n = {{"op", "translate"}, {"offset", std::move(at)}, {"child", {{"op", "sphere"}, {"radius", r}}}};
  if (!colour.is_null()) n["color"] = std::move(colour);
  return n;
}

ColourSample colour_at(const Module& m, glm::dvec3 p) {
  Evaluator<Coloured<double>> e(m, {}, false);
  return colours_at(e, {p}, 1)[0];
}
ColourSample colour_at(const json& scene, glm::dvec3 p) { return colour_at(optimize(lower_scene(scene_from(scene.dump()))), p); }

void require_colour(const ColourSample& c, glm::dvec3 expected) {
  INFO("colour (" << c.colour.x << ", " << c.colour.y << ", " << c.colour.z << "), expected (" << expected.x << ", " << expected.y
                  << ", " << expected.z << ")");
  REQUIRE(glm::length(c.colour - expected) < kExact);
}

const glm::dvec3 kRed{1, 0, 0}, kBlue{0, 0, 1}, kGrey{kDefaultColour[0], kDefaultColour[1], kDefaultColour[2]};

std::string snippet(const json& scene, Target target = Target::Glsl410) {
  CompileOptions o;
  o.target = target;
  return compile_scene(scene_from(scene.dump()), o, "test.json").glsl;
}

// The text of one function of a snippet: from its signature to the closing brace at column 0.
std::string function_text(const std::string& code, const std::string& signature) {
  std::size_t at = code.find(signature);
  if (at == std::string::npos) return "";
  return code.substr(at, code.find("\n}\n", at) + 3 - at);
}

// The scene with every colour taken out: color members dropped, color nodes replaced by their
// child, instances without colours.
json without_colours(json j) {
  if (j.is_array()) {
    for (auto& e : j) e = without_colours(e);
    return j;
  }
  if (!j.is_object()) return j;
  if (j.contains("op") && j["op"] == "color") return without_colours(j["child"]);
  if (j.contains("op")) {
    j.erase("color");
    j.erase("colors");
  }
  for (auto& [k, v] : j.items())
    if (k != "params") v = without_colours(v);
  return j;
}

}  // namespace

TEST_CASE("any node takes a color member and a color node paints its child") {
  json s = scene_of({{"op", "union"},
                     {"children", {sphere(1, {-2, 0, 0}, {1, 0, 0}),
                                   {{"op", "color"}, {"color", {0, 0, 1}}, {"child", sphere(1, {2, 0, 0})}}}}});
  require_colour(colour_at(s, {-2.5, 0, 0}), kRed);
  require_colour(colour_at(s, {2.5, 0, 0}), kBlue);
  // A vec3 param drives a colour (its range within [0, 1]).
  json p = scene_of({{"op", "sphere"}, {"radius", 1}, {"color", {{"param", "tint"}}}},
                    {{"tint", {{"type", "vec3"}, {"default", {0.25, 0.5, 0.75}}, {"min", 0}, {"max", 1}}}});
  require_colour(colour_at(p, {0, 2, 0}), {0.25, 0.5, 0.75});
  CHECK(snippet(p).find("uniform vec3 u_tint") != std::string::npos);
}

TEST_CASE("colour errors name the member and what is allowed") {
  auto e = errors_of(scene_of({{"op", "sphere"}, {"radius", 1}, {"color", {1, 1.5, 0}}}).dump());
  CHECK(has_error(e, "/root/color/1", "must be >= 0 and <= 1"));
  e = errors_of(scene_of({{"op", "sphere"}, {"radius", 1}, {"color", "red"}}).dump());
  CHECK(has_error(e, "/root/color", "[x, y, z], one number for all three"));
  // A param feeding a colour must stay within [0, 1] over its whole range.
  e = errors_of(scene_of({{"op", "sphere"}, {"radius", 1}, {"color", {{"param", "c"}}}},
                         {{"c", {{"type", "vec3"}, {"default", {0.5, 0.5, 0.5}}}}})
                    .dump());
  CHECK(has_error(e, "/root/color", "c"));
  json positions = {{"type", "vec3_array"}, {"default", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}};
  auto instances = [&](json colours) {
    return scene_of({{"op", "instances"}, {"positions", "pos"}, {"colors", "col"}, {"child", {{"op", "sphere"}, {"radius", 0.2}}}},
                    {{"pos", positions}, {"col", std::move(colours)}});
  };
  e = errors_of(instances({{"type", "vec3_array"}, {"default", json::array()}, {"max_count", 2}, {"static", true}}).dump());
  CHECK(has_error(e, "/root/colors", "at least one colour"));
  e = errors_of(instances({{"type", "vec3_array"}, {"default", {{1, 0, 0}, {0, 1, 0}, {0, 0, 2}}}, {"static", true}}).dump());
  CHECK(has_error(e, "/root/colors", "within [0, 1]"));
  e = errors_of(instances({{"type", "vec3_array"}, {"default", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}).dump());
  CHECK(has_error(e, "/root/colors", "\"min\" and \"max\""));
  e = errors_of(instances({{"type", "vec3"}, {"default", {1, 0, 0}}}).dump());
  CHECK(has_error(e, "/root/colors", "vec3_array"));
}

TEST_CASE("booleans take the colour of the child that decides") {
  const json red = sphere(1, {-0.5, 0, 0}, {1, 0, 0}), blue = sphere(1, {0.5, 0, 0}, {0, 0, 1});
  json u = scene_of({{"op", "union"}, {"children", {red, blue}}});
  require_colour(colour_at(u, {-1.8, 0, 0}), kRed);
  require_colour(colour_at(u, {1.8, 0, 0}), kBlue);
  // Intersection: the farther surface bounds the lens, so each side of the lens has the colour of
  // the sphere whose surface it is.
  json i = scene_of({{"op", "intersection"}, {"children", {red, blue}}});
  require_colour(colour_at(i, {-0.6, 0, 0}), kBlue);  // the blue sphere's surface at x = -0.5
  require_colour(colour_at(i, {0.6, 0, 0}), kRed);
  // Subtraction: the cut face has the cutter's colour, the rest the first child's.
  json d = scene_of({{"op", "subtraction"}, {"children", {red, blue}}});
  require_colour(colour_at(d, {-0.4, 0, 0}), kBlue);   // nearest the cut face at x = -0.5
  require_colour(colour_at(d, {-1.6, 0, 0}), kRed);
  // A surface no colour reaches is the default grey.
  json g = scene_of({{"op", "union"}, {"children", {red, sphere(1, {4, 0, 0})}}});
  require_colour(colour_at(g, {5.2, 0, 0}), kGrey);
  // The decision's margin is the gap between the sides' distances.
  CHECK(colour_at(u, {-1.8, 0, 0}).margin == Approx(1.0).margin(1e-12));
}

TEST_CASE("smooth blends mix colours by the blend's derivative in each kernel") {
  // Two spheres whose seam is blended: at points along the seam the colour must be
  // mix(blue, red, w) with w the share of the red side in the value, measured here as the blend's
  // central difference in the red child's distance (independent of the weight code). Tolerance:
  // the difference quotient's error, about h^2 times the third derivative over k^2 plus
  // rounding 1e-16 / h: below 1e-6 for h = 1e-5 and k = 0.8.
  const double k = 0.8, h = 1e-5;
  for (int kernel = 0; kernel < 3; ++kernel) {
    INFO("kernel " << kernel_names()[static_cast<std::size_t>(kernel)]);
    json s = scene_of({{"op", "smooth_union"}, {"k", k}, {"kernel", kernel_names()[static_cast<std::size_t>(kernel)]},
                       {"children", {sphere(1, {-1, 0, 0}, {1, 0, 0}), sphere(1, {1, 0, 0}, {0, 0, 1})}}});
    for (double x : {-0.3, -0.1, 0.0, 0.05, 0.2, 0.35}) {
      const glm::dvec3 p{x, 0.6, 0.1};
      const double a = glm::length(p - glm::dvec3(-1, 0, 0)) - 1, b = glm::length(p - glm::dvec3(1, 0, 0)) - 1;
      const double w = (cpu::smin(kernel, a + h, b, k) - cpu::smin(kernel, a - h, b, k)) / (2 * h);
      const ColourSample c = colour_at(s, p);
      const glm::dvec3 expected = kBlue * (1 - w) + kRed * w;
      INFO("x " << x << " weight " << w);
      CHECK(glm::length(c.colour - expected) < 1e-6);
      CHECK(c.slack > 0);  // a mix of two colours is allowed a weight's error in the check
    }
  }
  // On the seam of equal children both weigh one half.
  json s = scene_of({{"op", "smooth_union"}, {"k", 0.5}, {"children", {sphere(1, {-1, 0, 0}, {1, 0, 0}), sphere(1, {1, 0, 0}, {0, 0, 1})}}});
  require_colour(colour_at(s, {0, 0.3, 0}), {0.5, 0, 0.5});
}

TEST_CASE("the outer colour paints over the inner one") {
  const json inner = {{"op", "union"}, {"children", {sphere(1, {0, 0, 0}, {0, 0, 1}), sphere(1, {3, 0, 0})}}};
  json s = scene_of({{"op", "color"}, {"color", {1, 0, 0}}, {"child", inner}});
  require_colour(colour_at(s, {0, 1.5, 0}), kRed);
  require_colour(colour_at(s, {3, 1.5, 0}), kRed);
  // The unoptimized IR keeps the inner colour node and paints the same.
  Module lowered = lower_scene(scene_from(s.dump()));
  require_colour(colour_at(lowered, {0, 1.5, 0}), kRed);
  // The optimizer drops a colour painted over: color(a, color(b, x)) is color(a, x).
  const json blue = {{"op", "color"}, {"color", {0, 0, 1}}, {"child", {{"op", "sphere"}, {"radius", 1}}}};
  json nested = scene_of({{"op", "color"}, {"color", {1, 0, 0}}, {"child", blue}});
  Module m = optimize(lower_scene(scene_from(nested.dump())));
  std::size_t colour_nodes = 0;
  for (const Node& n : m.nodes()) colour_nodes += n.is_shape && n.kind() == KindId::Color;
  CHECK(colour_nodes == 1);
}

TEST_CASE("instances take their colours from the colours array") {
  for (std::string combine : {"union", "smooth_union"}) {
    INFO(combine);
    json s = scene_of({{"op", "instances"}, {"positions", "pos"}, {"colors", "col"}, {"combine", combine}, {"k", 0.1},
                       {"child", {{"op", "sphere"}, {"radius", 0.5}}}},
                      {{"pos", {{"type", "vec3_array"}, {"default", {{0, 0, 0}, {3, 0, 0}, {6, 0, 0}}}}},
                       {"col", {{"type", "vec3_array"}, {"default", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, {"static", true}}}});
    require_colour(colour_at(s, {0, 0.7, 0}), kRed);
    require_colour(colour_at(s, {3, 0.7, 0}), {0, 1, 0});
    require_colour(colour_at(s, {6, 0.7, 0}), kBlue);
    // The shader reads them from a constant array beside the positions.
    CHECK(snippet(s).find("const vec3 sdfc_colours") != std::string::npos);
  }
  // A palette shorter than the positions repeats: copy i takes colour i mod 2.
  json palette = scene_of({{"op", "instances"}, {"positions", "pos"}, {"colors", "col"}, {"child", {{"op", "sphere"}, {"radius", 0.5}}}},
                          {{"pos", {{"type", "vec3_array"}, {"default", {{0, 0, 0}, {3, 0, 0}, {6, 0, 0}}}, {"max_count", 8}}},
                           {"col", {{"type", "vec3_array"}, {"default", {{1, 0, 0}, {0, 0, 1}}}, {"min", 0}, {"max", 1}}}});
  require_colour(colour_at(palette, {0, 0.7, 0}), kRed);
  require_colour(colour_at(palette, {3, 0.7, 0}), kBlue);
  require_colour(colour_at(palette, {6, 0.7, 0}), kRed);
  CHECK(snippet(palette).find(" % max(min(sdfc_count_col, 2), 1)]") != std::string::npos);
}

TEST_CASE("a scene without colour gets no colour function") {
  json s = scene_of({{"op", "union"}, {"children", {sphere(1, {0, 0, 0}), sphere(1, {2, 0, 0})}}});
  CHECK(!uses_colour(optimize(lower_scene(scene_from(s.dump())))));
  for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450, Target::Shadertoy}) {
    CHECK(snippet(s, t).find("sceneColor") == std::string::npos);
    CHECK(snippet(s, t).find("smin_weight") == std::string::npos);
  }
  CompileOptions full;
  full.full_shader = true;
  CHECK(compile_scene(scene_from(s.dump()), full, "t.json").glsl.find("sceneColor") == std::string::npos);
}

TEST_CASE("colours leave sceneSDF as the scene without them writes it") {
  // Every example and the gallery: the coloured scene's sceneSDF, character for character, is the
  // uncoloured scene's, for every target; the colour function comes after it.
  std::size_t coloured = 0;
  for (const auto& path : example_paths()) {
    INFO(path);
    json scene = json::parse(read_text(path));
    if (!uses_colour(optimize(lower_scene(scene_from(scene.dump()))))) continue;
    ++coloured;
    for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450, Target::Shadertoy}) {
      INFO(target_name(t));
      const std::string with = snippet(scene, t), without = snippet(without_colours(scene), t);
      const std::string f = function_text(with, "float sceneSDF(vec3 p) {");
      REQUIRE(!f.empty());
      CHECK(f == function_text(without, "float sceneSDF(vec3 p) {"));
      CHECK(with.find("vec3 sceneColor(vec3 p) {") > with.find("float sceneSDF(vec3 p) {"));
    }
  }
  CHECK(coloured >= 2);  // the gallery and another example have colour
  // A colour between two translates blocks no merge: sceneSDF is the uncoloured scene's still.
  const json inner = {{"op", "translate"}, {"offset", {0, 2, 0}}, {"child", {{"op", "sphere"}, {"radius", 1}}}};
  const json painted = {{"op", "color"}, {"color", {1, 0, 0}}, {"child", inner}};
  json nested = scene_of({{"op", "translate"}, {"offset", {1, 0, 0}}, {"child", painted}});
  CHECK(function_text(snippet(nested), "float sceneSDF(vec3 p) {") == function_text(snippet(without_colours(nested)), "float sceneSDF(vec3 p) {"));
  // Empty instances next to a colour: no colour code in sceneSDF, the default colour in sceneColor.
  const json red = {{"op", "sphere"}, {"radius", 1}, {"color", {1, 0, 0}}};
  const json none = {{"op", "instances"}, {"positions", "e"}, {"child", {{"op", "sphere"}, {"radius", 1}}}};
  json empty = scene_of({{"op", "intersection"}, {"children", {red, none}}},
                        {{"e", {{"type", "vec3_array"}, {"default", json::array()}, {"max_count", 1}, {"static", true}}}});
  const std::string code = snippet(empty);
  CHECK(function_text(code, "float sceneSDF(vec3 p) {").find("vec3 c") == std::string::npos);  // no colour temporaries
  require_colour(colour_at(empty, {0, 0, 0}), kGrey);  // the empty instances decide (1e30 > -1)
}
