// The random scene generator and the shrinker behind differential fuzzing: every scene it makes is
// valid, compiles and evaluates; the shrinker keeps scenes valid and failing while it cuts them down.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "check/differential.h"
#include "check/random_scene.h"
#include "check/shrink.h"
#include "eval/eval.h"
#include "ir/ir.h"
#include "passes/pass.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

bool is_valid(const json& scene) {
  DiagnosticSink sink("x.json");
  Scene s;
  return load_scene_text(scene.dump(), sink, s);
}

// Every "op" of every node object, wherever it is in the document.
void collect_ops(const json& j, std::multiset<std::string>& ops) {
  if (j.is_object()) {
    if (j.contains("op") && j["op"].is_string()) ops.insert(j["op"].get<std::string>());
    for (const auto& [key, v] : j.items()) collect_ops(v, ops);
  } else if (j.is_array()) {
    for (const auto& v : j) collect_ops(v, ops);
  }
}

std::size_t node_count(const json& scene) {
  std::multiset<std::string> ops;
  collect_ops(scene, ops);
  return ops.size();
}

bool contains_op(const json& scene, const std::string& op) {
  std::multiset<std::string> ops;
  collect_ops(scene, ops);
  return ops.count(op) > 0;
}

// How often each named node is referenced from a child position.
void count_refs(const json& j, const json& names, std::map<std::string, int>& refs) {
  if (j.is_string() && names.contains(j.get<std::string>())) ++refs[j.get<std::string>()];
  if (j.is_object() && j.contains("op") && j["op"].is_string()) {
    const NodeKind* k = find_kind(j["op"].get<std::string>());
    REQUIRE(k != nullptr);
    for (const auto& f : k->fields) {
      if (!j.contains(f.name)) continue;
      if (f.type == FieldType::Node) count_refs(j[f.name], names, refs);
      if (f.type == FieldType::NodeList)
        for (const auto& c : j[f.name]) count_refs(c, names, refs);
    }
  }
}

std::map<std::string, int> named_refs(const json& scene) {
  std::map<std::string, int> refs;
  if (!scene.contains("nodes")) return refs;
  const json& names = scene["nodes"];
  count_refs(scene["root"], names, refs);
  for (const auto& [name, body] : names.items()) count_refs(body, names, refs);
  return refs;
}

// Levels of nesting below a child position, following named references.
std::size_t nesting(const json& j, const json& scene) {
  if (j.is_string()) return nesting(scene["nodes"][j.get<std::string>()], scene);
  const NodeKind* k = find_kind(j["op"].get<std::string>());
  std::size_t deepest = 0;
  for (const auto& f : k->fields) {
    if (!j.contains(f.name)) continue;
    if (f.type == FieldType::Node) deepest = std::max(deepest, nesting(j[f.name], scene));
    if (f.type == FieldType::NodeList)
      for (const auto& c : j[f.name]) deepest = std::max(deepest, nesting(c, scene));
  }
  return deepest + 1;
}

double distance_at_origin(const json& scene) {
  DiagnosticSink sink("x.json");
  Scene s;
  if (!load_scene_text(scene.dump(), sink, s)) throw std::runtime_error("invalid scene reached a predicate");
  Module m = optimize(lower_scene(s));
  Evaluator<double> e(m);
  return e.distance_at(glm::dvec3(0, 0, 0));
}

}  // namespace

TEST_CASE("random scenes are valid and cover the catalogue and share named nodes and use params") {
  std::set<std::string> ops_seen;
  int shared = 0, with_uniforms = 0, with_static = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    json scene = random_scene(seed);
    INFO("seed " << seed << ": " << scene.dump());
    scene_from(scene.dump());
    std::multiset<std::string> ops;
    collect_ops(scene, ops);
    ops_seen.insert(ops.begin(), ops.end());
    for (const auto& [name, uses] : named_refs(scene)) {
      CHECK(uses >= 1);  // the generator names a node only where it uses it
      if (uses >= 2) {
        ++shared;
        break;
      }
    }
    bool uniform = false, fixed = false;
    if (scene.contains("params"))
      for (const auto& [name, p] : scene["params"].items()) {
        bool is_static = p.contains("static") && p["static"].get<bool>();
        (is_static ? fixed : uniform) = true;
      }
    with_uniforms += uniform;
    with_static += fixed;
  }
  for (const auto& kind : catalogue()) {
    INFO("op " << kind.op);
    CHECK(ops_seen.count(kind.op) == 1);
  }
  CHECK(shared >= 30);
  CHECK(with_uniforms >= 60);
  CHECK(with_static >= 30);
}

TEST_CASE("random scenes are deterministic per seed and differ between seeds") {
  std::set<std::string> dumps;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    std::string a = random_scene(seed).dump();
    CHECK(a == random_scene(seed).dump());
    dumps.insert(a);
  }
  CHECK(dumps.size() == 100);
  RandomSceneOptions o;
  o.edge_probability = 0.5;
  CHECK(random_scene(7, o).dump() == random_scene(7, o).dump());
  CHECK(random_scene(7, o).dump() != random_scene(7).dump());
}

TEST_CASE("random scenes respect the nesting and child limits") {
  for (std::size_t depth : {1, 2, 3, 6}) {
    for (std::size_t children : {1, 2, 4}) {
      RandomSceneOptions o;
      o.max_depth = depth;
      o.max_children = children;
      o.share_probability = 0.5;
      for (std::uint64_t seed = 0; seed < 40; ++seed) {
        json scene = random_scene(seed, o);
        INFO("depth " << depth << ", children " << children << ", seed " << seed << ": " << scene.dump());
        CHECK(is_valid(scene));
        CHECK(nesting(scene["root"], scene) <= depth);
        std::vector<const json*> pending = {&scene};
        while (!pending.empty()) {
          const json& j = *pending.back();
          pending.pop_back();
          if (j.is_object() && j.contains("op"))
            for (const auto& f : find_kind(j["op"].get<std::string>())->fields)
              if (f.type == FieldType::NodeList && j.contains(f.name)) {
                CHECK(j[f.name].size() >= f.min_children);
                CHECK(j[f.name].size() <= std::max(f.min_children, children));
              }
          if (j.is_structured())
            for (const auto& v : j) pending.push_back(&v);
        }
      }
    }
  }
}

TEST_CASE("random scenes compile for glsl410 and evaluate to finite distances") {
  const std::vector<glm::dvec3> points = {{0, 0, 0}, {1, 0.5, -0.3}, {-2.5, 1.25, 0.75}, {0.1, -3, 2}, {4, 4, -4}};
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    json doc = random_scene(seed);
    INFO("seed " << seed << ": " << doc.dump());
    Scene scene = scene_from(doc.dump());
    CompileOptions o;
    REQUIRE_NOTHROW(compile_scene(scene, o, "r.json"));
    // The evaluator keeps a reference to its module, so the module must outlive it.
    Module m = optimize(lower_scene(scene));
    Evaluator<double> e(m);
    for (const auto& p : points) {
      INFO("at " << p.x << ", " << p.y << ", " << p.z);
      CHECK(std::isfinite(e.distance_at(p)));
    }
  }
}

TEST_CASE("shrinking to a torus leaves the torus and at most one node around it") {
  int shrunk = 0;
  for (std::uint64_t seed = 0; seed < 400 && shrunk < 5; ++seed) {
    json scene = random_scene(seed);
    if (!contains_op(scene, "torus") || node_count(scene) < 4) continue;
    ++shrunk;
    INFO("seed " << seed << ": " << scene.dump());
    json small = shrink_scene(scene, [](const json& s) { return contains_op(s, "torus"); });
    INFO("shrunk: " << small.dump());
    CHECK(is_valid(small));
    CHECK(contains_op(small, "torus"));
    CHECK(node_count(small) <= 2);
    CHECK(small["root"].is_object());
    CHECK_FALSE(small.contains("nodes"));
  }
  CHECK(shrunk == 5);
}

TEST_CASE("shrinking under a semantic predicate keeps it true and never grows the scene") {
  int shrunk = 0;
  for (std::uint64_t seed = 0; seed < 400 && shrunk < 5; ++seed) {
    json scene = random_scene(seed);
    if (node_count(scene) < 3 || !(distance_at_origin(scene) < 0)) continue;
    ++shrunk;
    INFO("seed " << seed << ": " << scene.dump());
    std::size_t calls = 0;
    json small = shrink_scene(scene, [&](const json& s) {
      ++calls;
      return distance_at_origin(s) < 0;
    }, 2000);
    INFO("shrunk: " << small.dump());
    CHECK(is_valid(small));
    CHECK(distance_at_origin(small) < 0);
    CHECK(calls <= 2000);
    CHECK(node_count(small) <= node_count(scene));
    // A unit sphere at the origin satisfies the predicate, so a scene of three or more nodes shrinks.
    CHECK(node_count(small) < node_count(scene));
  }
  CHECK(shrunk == 5);
}

TEST_CASE("the shrinker only returns valid scenes and only asks about valid ones and respects max_attempts") {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    json scene = random_scene(seed);
    INFO("seed " << seed << ": " << scene.dump());
    for (std::size_t limit : {0, 1, 7, 60}) {
      std::size_t calls = 0, invalid = 0;
      // A predicate that accepts an arbitrary-looking, deterministic half of the candidates.
      auto predicate = [&](const json& s) {
        ++calls;
        if (!is_valid(s)) ++invalid;
        return std::hash<std::string>{}(s.dump()) % 2 == 0;
      };
      json small = shrink_scene(scene, predicate, limit);
      INFO("limit " << limit << ", shrunk: " << small.dump());
      CHECK(calls <= limit);
      CHECK(invalid == 0);
      CHECK(is_valid(small));
      if (limit == 0) CHECK(small == scene);
      if (small != scene) CHECK(std::hash<std::string>{}(small.dump()) % 2 == 0);
    }
  }
  json invalid = {{"version", 1}, {"root", {{"op", "sphere"}, {"radius", -1}}}};
  CHECK_THROWS_AS(shrink_scene(invalid, [](const json&) { return true; }), std::invalid_argument);
}

namespace {

// Calls f(field name, param definition, component or -1) for every param reference under a node
// field, wherever it is in the document (components of a vec3 array of scalars get their index).
template <typename F>
void for_param_refs(const json& j, const json& params, const F& f, const std::string& field = "") {
  if (j.is_object()) {
    if (j.contains("param") && j["param"].is_string() && params.contains(j["param"].get<std::string>())) {
      f(field, params[j["param"].get<std::string>()], -1);
      return;
    }
    for (const auto& [key, v] : j.items()) for_param_refs(v, params, f, key);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const json& v = j[i];
      if (v.is_object() && v.contains("param") && j.size() == 3 && params.contains(v["param"].get<std::string>()))
        f(field, params[v["param"].get<std::string>()], static_cast<int>(i));
      else
        for_param_refs(v, params, f, field);
    }
  }
}

}  // namespace

// Issue 11: the generator's param bounds started at 1e-3 for periods, so a uniform period never had
// a zero component and a wrong period-0 guard in the repetition code survived every semantic test.
TEST_CASE("random scenes give uniform params every value the spec allows with exact 0 periods included") {
  RandomSceneOptions o;
  o.param_probability = 0.6;
  o.edge_probability = 0.3;
  int zero_uniform_periods = 0, pinned = 0, edge_defaults = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    json scene = random_scene(seed, o);
    INFO("seed " << seed << ": " << scene.dump());
    if (!scene.contains("params")) continue;
    const json& params = scene["params"];
    for_param_refs(scene["root"], params, [&](const std::string& field, const json& p, int component) {
      bool is_static = p.contains("static") && p["static"].get<bool>();
      if (p["type"] == "vec3_array") return;
      const json& d = p["default"];
      auto component_of = [&](const json& v, int c) { return v.is_array() ? v[static_cast<std::size_t>(std::max(c, 0))] : v; };
      bool any_zero = false;
      if (d.is_array()) {
        for (std::size_t c = 0; c < d.size(); ++c) any_zero |= d[c].get<double>() == 0.0;
      } else {
        any_zero = d.get<double>() == 0.0;
      }
      for (double e : {1e-30, -1e-30, 1e6, 1e-6})
        if (d.is_array() ? std::any_of(d.begin(), d.end(), [&](const json& x) { return x.get<double>() == e; }) : d.get<double>() == e)
          ++edge_defaults;
      if (field == "period" && any_zero && !is_static) ++zero_uniform_periods;
      if (!is_static && p.contains("min") && p.contains("max")) {
        const json& lo = p["min"];
        const json& hi = p["max"];
        for (int c = 0; c < (d.is_array() ? 3 : 1); ++c)
          if (component_of(lo, c) == component_of(hi, c)) ++pinned;
      }
      (void)component;
    });
  }
  CHECK(zero_uniform_periods >= 3);
  CHECK(pinned >= 3);  // [0, 0] bounds: the only interval from 0 a period allows
  CHECK(edge_defaults >= 5);
}

TEST_CASE("random scenes with uniform zero periods pass the interpreter against the double reference") {
  // The period-0 guard: a uniform zero component leaves that axis alone in float as in double.
  RandomSceneOptions o;
  o.param_probability = 0.6;
  o.edge_probability = 0.3;
  std::size_t checked = 0, uncomparable = 0;
  for (std::uint64_t seed = 0; seed < 400 && checked < 10; ++seed) {
    json scene = random_scene(seed, o);
    std::string text = scene.dump();
    if (text.find("\"period\"") == std::string::npos || !scene.contains("params")) continue;
    Scene s = scene_from(text);
    Module m = optimize(lower_scene(s));
    Evaluator<float> f(m);
    std::vector<glm::dvec3> pts = random_points(static_cast<std::uint32_t>(seed), 300, 3.0);
    std::vector<double> got;
    for (const auto& p : pts) got.push_back(f.distance_at(p));
    DifferentialReport r = compare_to_reference(m, pts, got, "float interpreter");
    INFO("seed " << seed << ": " << text << "\n" << r.summary());
    // A graph float cannot resolve at most of its points holds nothing (kMinComparedShare): drawn
    // again, as sdfc fuzz does, and counted.
    if (!r.enough_compared()) {
      CHECK(r.outside == 0);
      ++uncomparable;
      continue;
    }
    CHECK(r.ok());
    ++checked;
  }
  CHECK(checked >= 5);
  CHECK(uncomparable <= checked);
}
