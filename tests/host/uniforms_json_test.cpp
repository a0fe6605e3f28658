// The uniforms JSON's answers to what a host would otherwise guess (spec/scene-format.md, "Outputs"),
// each held to the generated code itself rather than to the code that wrote it: must_be_set against
// the declaration's text on every target, has_color against the snippet, the groups' rule
// (reimplemented here from the JSON's words) against their default, the camera against the scene.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>

#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

// What follows `name` on the line of `glsl` that declares it (as `NAME;`, `NAME = ...;` or
// `NAME[N]...`: past any layout qualifier, whose `set = 0` is no initializer), or "".
std::string declaration_of(const std::string& glsl, const std::string& name) {
  std::size_t start = 0;
  while (start < glsl.size()) {
    std::size_t end = glsl.find('\n', start);
    if (end == std::string::npos) end = glsl.size();
    std::string line = glsl.substr(start, end - start);
    start = end + 1;
    bool declares = line.rfind("uniform ", 0) == 0 || line.rfind("const ", 0) == 0 || line.rfind("#define ", 0) == 0 ||
                    line.rfind("  ", 0) == 0 || line.rfind("layout(", 0) == 0;
    std::size_t at = line.find(" " + name);
    if (!declares || at == std::string::npos) continue;
    char next = at + 1 + name.size() < line.size() ? line[at + 1 + name.size()] : '\0';
    if (next == ';' || next == ' ' || next == '[') return line.substr(at);
  }
  return "";
}

// The groups' boxes by the JSON's stated rule (group_size, group_padding), in double, then outward.
std::vector<float> boxes_by_rule(const json& groups, const json& positions, std::size_t active) {
  const std::size_t size = groups.at("group_size"), count = groups.at("array_size").get<std::size_t>() / 2;
  const double scale = groups.at("group_padding").at("scale"), empty = groups.at("group_padding").at("empty");
  std::vector<float> out;
  for (std::size_t g = 0; g < count; ++g) {
    float box[6];
    for (int a = 0; a < 3; ++a) {
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t i = g * size; i < std::min(active, g * size + size); ++i) {
        double v = positions.at(i).at(static_cast<std::size_t>(a)).get<double>();  // as the JSON writes it
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
      if (lo > hi) {
        box[a] = box[3 + a] = static_cast<float>(empty);
        continue;
      }
      double pad = scale * std::max({1.0, std::fabs(lo), std::fabs(hi)});
      float flo = static_cast<float>(lo - pad), fhi = static_cast<float>(hi + pad);
      box[a] = flo > lo - pad ? std::nextafter(flo, -FLT_MAX) : flo;
      box[3 + a] = fhi < hi + pad ? std::nextafter(fhi, FLT_MAX) : fhi;
    }
    out.insert(out.end(), box, box + 6);
  }
  return out;
}

}  // namespace

TEST_CASE("must_be_set is true exactly where the declaration has no initializer") {
  std::size_t entries = 0, set = 0;
  for (const auto& path : example_paths()) {
    Scene scene = scene_from(read_text(path));
    for (Target target : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450, Target::Shadertoy})
      for (bool full : {false, true}) {
        CompileOptions o;
        o.target = target;
        o.full_shader = full;
        CompileOutput out = compile_scene(scene, o, base_name(path));
        json doc = uniforms_json(out, o, scene);
        for (const auto& e : doc.at("uniforms")) {
          const std::string name = e.at("name");
          INFO(path << " " << target_name(target) << (full ? " full shader " : " snippet ") << name);
          std::string line = declaration_of(out.glsl, name);
          REQUIRE(!line.empty());
          // Shadertoy's are constants or #defines: values in the code, nothing to set.
          bool has_value = target == Target::Shadertoy || line.find(" = ") != std::string::npos;
          CHECK(e.at("must_be_set").get<bool>() == !has_value);
          ++entries;
          set += !has_value;
        }
      }
  }
  // Both answers occur: scalars with initializers on glsl410 and uniforms without elsewhere.
  CHECK(set > 0);
  CHECK(set < entries);
}

TEST_CASE("has_color camera and the tables unit say what the code and the scene say") {
  for (const auto& path : example_paths()) {
    Scene scene = scene_from(read_text(path));
    CompileOptions o;
    CompileOutput out = compile_scene(scene, o, base_name(path));
    json doc = uniforms_json(out, o, scene);
    INFO(path);
    CHECK(doc.at("has_color").get<bool>() == (out.glsl.find("vec3 sceneColor(vec3 p) {") != std::string::npos));
    const RenderSettings& r = scene.render_settings;
    CHECK(doc.at("camera").at("position") == json({r.camera_position[0], r.camera_position[1], r.camera_position[2]}));
    CHECK(doc.at("camera").at("target") == json({r.camera_target[0], r.camera_target[1], r.camera_target[2]}));
    CHECK(doc.at("camera").at("fov").get<double>() == r.fov);
    for (const auto& e : doc.at("uniforms"))
      if (e.at("role") == "tables") {
        // The sampler has no binding qualifier on glsl410: it reads unit 0 until set.
        CHECK(e.at("unit") == 0);
        CHECK(out.glsl.find("uniform sampler2D sdfc_tables;") != std::string::npos);
      }
  }
}

TEST_CASE("the groups' stated rule gives their default bit for bit") {
  std::size_t checked = 0;
  for (const auto& path : example_paths()) {
    Scene scene = scene_from(read_text(path));
    CompileOptions o;
    CompileOutput out = compile_scene(scene, o, base_name(path));
    json doc = uniforms_json(out, o, scene);
    for (const auto& g : doc.at("uniforms")) {
      if (g.at("role") != "groups") continue;
      INFO(path << " " << g.at("name"));
      json positions, count;
      for (const auto& e : doc.at("uniforms")) {
        if (e.at("name") == g.at("of")) positions = e.at("default");
        if (e.at("role") == "count" && e.at("param") == g.at("param")) count = e.at("default");
      }
      REQUIRE(positions.is_array());
      REQUIRE(count.is_number());
      std::vector<float> rule = boxes_by_rule(g, positions, count.get<std::size_t>());
      REQUIRE(rule.size() == 3 * g.at("default").size());
      for (std::size_t i = 0; i < rule.size(); ++i)
        CHECK(rule[i] == static_cast<float>(g.at("default").at(i / 3).at(i % 3).get<double>()));
      ++checked;
    }
  }
  CHECK(checked >= 2);  // bouncy_balls and marble_bowl
}
