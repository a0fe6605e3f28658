// The catalogue drives everything: every kind has CPU and GLSL implementations, and the docs in
// spec/ are exactly what the catalogue generates.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

#include "glsl/emit.h"
#include "kinds/docs.h"
#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

TEST_CASE("the catalogue lists every kind once in id order") {
  REQUIRE(catalogue().size() == kKindCount);
  for (std::size_t i = 0; i < kKindCount; ++i) {
    CHECK(static_cast<std::size_t>(catalogue()[i].id) == i);
    CHECK(find_kind(catalogue()[i].op) == &catalogue()[i]);
  }
}

// One place per kind (issue 27): each kind file gives everything its form needs, and nothing decides
// for a kind it does not name. This fails for a kind file that leaves a piece out.
TEST_CASE("every kind has every piece its form needs") {
  std::map<std::string, std::size_t> helper_at;
  for (const auto& h : helper_sources()) {
    INFO("helper " << h.name);
    CHECK(helper_at.emplace(h.name, helper_at.size()).second);  // one helper of each name
    for (const auto& dep : h.deps) {
      INFO("needs " << dep);
      REQUIRE(helper_at.count(dep));  // written before it (the output keeps this order)
    }
  }
  for (const auto& kind : catalogue()) {
    INFO(kind.op << " (" << form_name(kind.cpu.form) << ")");
    CHECK(kind.cpu.complete());
    CHECK(kind.ir_args == shape_arg_names(kind.id));
    if (kind.cpu.form == Form::Expanded) {
      CHECK(kind.id == KindId::Iterate);  // only lowering's own expansion
      continue;
    }
    CHECK(kind.bounds != nullptr);
    CHECK_FALSE(kind.bounds_doc.empty());
    CHECK(kind.tolerance != nullptr);
    CHECK(!kind.lipschitz_rule == kind.lipschitz_doc.empty());
    for (const auto& h : kind.glsl.helpers) CHECK(h.code.find(h.name + "(") != std::string::npos);
    if (kind.cpu.form == Form::Instances) {
      CHECK(kind.glsl.call.empty());
      CHECK(kind.glsl.emit == nullptr);
      continue;
    }
    // Exactly one of a helper call and the kind's own code.
    CHECK(kind.glsl.call.empty() == (kind.glsl.emit != nullptr));
    if (!kind.glsl.call.empty()) {
      // The helper called takes the point and every arg: its parameter list has one more entry than
      // the kind has args (a helper and a kind that drift apart by a field fail here).
      REQUIRE(helper_at.count(kind.glsl.call));
      const std::string& code = helper_sources()[helper_at[kind.glsl.call]].code;
      const auto open = code.find(kind.glsl.call + "(vec3 p");
      REQUIRE(open != std::string::npos);
      const auto close = code.find(')', open);
      const std::string params = code.substr(open, close - open);
      CHECK(static_cast<std::size_t>(std::count(params.begin(), params.end(), ',')) == kind.ir_args.size());
    }
    // The kind's fields: every IR arg and attr names something the bodies read by name.
    for (const auto& a : kind.ir_args) CHECK_FALSE(a.empty());
  }
}

TEST_CASE("the issue's node kinds are all present") {
  for (const char* op : {"sphere", "box", "round_box", "torus", "capsule", "capped_cylinder", "capped_cone", "plane",
                         "ellipsoid", "octahedron", "union", "intersection", "subtraction", "smooth_union",
                         "smooth_intersection", "smooth_subtraction", "translate", "rotate", "scale", "round", "onion",
                         "mirror", "repeat", "repeat_finite", "instances", "iterate"})
    CHECK(find_kind(op) != nullptr);
}

TEST_CASE("every kind has a CPU implementation with finite results") {
  for (const auto& kind : catalogue()) {
    for (int v = 0; v < variant_count(kind); ++v) {
      INFO(kind.op << " variant " << v);
      Module m = lower_scene(scene_from(sample_scene(kind, v).dump()));
      Evaluator<float> ef(m);
      Evaluator<double> ed(m);
      // Random points: exactly on a repeat cell border the field of an off-centre child jumps, and
      // float and double may pick different cells there (spec/tolerance.md).
      for (const auto& p : random_points(3, 300, 3.0)) {
        float f = ef.distance({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        double d = ed.distance_at(p);
        REQUIRE(std::isfinite(f));
        REQUIRE(std::isfinite(d));
        // Float vs double of the same graph: relative 1e-4 of max(1, |d|) covers float rounding of
        // lengths and folds at |p| <= 3 (the differential tolerance policy is stricter and per scene).
        CHECK(std::fabs(static_cast<double>(f) - d) <= 1e-4 * std::max(1.0, std::fabs(d)));
      }
    }
  }
}

TEST_CASE("spec/nodes.md contains the generated node table") {
  std::string spec = read_text(source_dir() + "/spec/nodes.md");
  INFO("regenerate with: build/sdfc catalogue --markdown, pasted between the markers in spec/nodes.md");
  auto begin = spec.find("<!-- BEGIN GENERATED: sdfc catalogue --markdown -->\n");
  auto end = spec.find("<!-- END GENERATED -->");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  begin += std::string("<!-- BEGIN GENERATED: sdfc catalogue --markdown -->\n").size();
  CHECK(spec.substr(begin, end - begin) == catalogue_markdown());
}

TEST_CASE("spec/scene.schema.json is the generated schema") {
  INFO("regenerate with: build/sdfc schema > spec/scene.schema.json");
  auto file = nlohmann::json::parse(read_text(source_dir() + "/spec/scene.schema.json"));
  CHECK(file == scene_json_schema());
}

TEST_CASE("the schema names every kind and its fields") {
  auto schema = scene_json_schema();
  // One if/then branch per kind (linear-time validation: tests/schema/check_schema.py).
  const auto& branches = schema["$defs"]["node"]["allOf"];
  REQUIRE(branches.size() == kKindCount);
  CHECK_FALSE(schema["$defs"]["node"].contains("oneOf"));
  for (std::size_t i = 0; i < kKindCount; ++i) {
    CHECK(branches[i]["if"]["properties"]["op"]["const"] == catalogue()[i].op);
    CHECK(schema["$defs"]["node"]["properties"]["op"]["enum"][i] == catalogue()[i].op);
    const auto& kind = branches[i]["then"];
    CHECK(kind["properties"]["op"]["const"] == catalogue()[i].op);
    for (const auto& f : catalogue()[i].fields) CHECK(kind["properties"].contains(f.name));
    CHECK(kind.contains("oneOf") == !catalogue()[i].forms.empty());  // the kind's forms, when it has any
  }
}

TEST_CASE("the schema describes every render and physics key the examples use") {
  auto schema = scene_json_schema();
  std::function<void(const nlohmann::json&, const nlohmann::json&, const std::string&)> walk =
      [&](const nlohmann::json& value, const nlohmann::json& s, const std::string& where) {
        if (!value.is_object() || !s.contains("properties")) return;
        for (auto it = value.begin(); it != value.end(); ++it) {
          INFO(where << "/" << it.key());
          REQUIRE(s["properties"].contains(it.key()));
          walk(it.value(), s["properties"][it.key()], where + "/" + it.key());
        }
      };
  std::size_t blocks = 0;
  for (const auto& path : example_paths()) {
    auto doc = nlohmann::json::parse(read_text(path));
    for (const char* block : {"render", "physics"})
      if (doc.contains(block)) {
        walk(doc[block], schema["properties"][block], path + ":/" + block);
        ++blocks;
      }
  }
  CHECK(blocks >= 6);
}

TEST_CASE("the schema excludes the lower bounds that the render and physics readers exclude") {
  const nlohmann::json schema = scene_json_schema();
  const nlohmann::json& render = schema["properties"]["render"]["properties"];
  const nlohmann::json& march = render["march"]["properties"];
  // (schema entry, scene text with the excluded bound, its pointer)
  const std::string sphere = R"({"version": 1, "root": {"op": "sphere", "radius": 1}, )";
  const std::vector<std::tuple<const nlohmann::json*, std::string, std::string>> cases = {
      {&march["epsilon"], R"("render": {"march": {"epsilon": 0}}})", "/render/march/epsilon"},
      {&march["max_distance"], R"("render": {"march": {"max_distance": 0}}})", "/render/march/max_distance"},
      {&march["normal_step"], R"("render": {"march": {"normal_step": 0}}})", "/render/march/normal_step"},
      {&march["step_scale"], R"("render": {"march": {"step_scale": 0}}})", "/render/march/step_scale"},
      {&march["relaxation"], R"("render": {"march": {"method": "relaxed", "relaxation": 1}}})", "/render/march/relaxation"},
      {&render["fog"]["properties"]["density"], R"("render": {"shading": "lit", "fog": {"density": 0}}})", "/render/fog/density"},
  };
  for (const auto& [entry, text, pointer] : cases) {
    INFO(pointer);
    REQUIRE(entry->contains("exclusiveMinimum"));
    CHECK_FALSE(entry->contains("minimum"));
    std::vector<Diagnostic> e = errors_of(sphere + text);
    CHECK(std::any_of(e.begin(), e.end(), [&](const Diagnostic& d) { return d.location == pointer; }));
  }
  CHECK(schema["properties"]["physics"]["properties"]["time_step"].contains("exclusiveMinimum"));
}
