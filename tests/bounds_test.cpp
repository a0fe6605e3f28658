// Bounds honesty and culling: every node's box (passes/bounds.cpp, rules in the catalogue) holds at
// sampled points outside it and at the worst point a local ascent finds from the worst of them, over
// the catalogue (over a child of growth 1 and one of growth 1/4) and random graphs, and the culled
// evaluation gives the unculled value where spec/nodes.md says it does. Each rule's own worst case,
// derived, is in tests/rules_worst_case_test.cpp.
#include <filesystem>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <random>

#include "check/random_scene.h"
#include "passes/culling.h"
#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

// Random param values within their ranges (defaults where a range is open), so the boxes are held
// for every value a uniform may take, not just the default.
std::vector<std::vector<double>> random_params(const Module& m, std::mt19937& rng) {
  std::vector<std::vector<double>> out(m.params.size());
  for (std::size_t i = 0; i < m.params.size(); ++i) {
    const Param& p = m.params[i];
    if (p.type == ParamType::Vec3Array) continue;  // positions keep their defaults (and count)
    out[i] = p.default_value;
    for (std::size_t c = 0; c < out[i].size(); ++c) {
      double lo = c < p.min.size() ? p.min[c] : -kInf, hi = c < p.max.size() ? p.max[c] : kInf;
      if (std::isfinite(lo) && std::isfinite(hi)) out[i][c] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
  }
  return out;
}

// Points outside the box: around it (within `margin` of its finite sides, +-10 on open axes) and far.
std::vector<glm::dvec3> points_outside(const Bounds& b, std::mt19937& rng, std::size_t count, double margin) {
  std::vector<glm::dvec3> pts;
  for (std::size_t tries = 0; pts.size() < count && tries < 50 * count; ++tries) {
    glm::dvec3 p;
    double far = tries % 10 == 0 ? 100.0 : 1.0;
    for (int a = 0; a < 3; ++a) {
      double lo = std::isfinite(b.lo[a]) ? b.lo[a] - margin * far : -10 * far;
      double hi = std::isfinite(b.hi[a]) ? b.hi[a] + margin * far : 10 * far;
      p[a] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    if (b.distance({p.x, p.y, p.z}) > 0) pts.push_back(p);
  }
  return pts;
}

struct Violation {
  std::size_t checked = 0, failed = 0, ascents = 0;
  std::string first;
};

// Every shape node of m: value(p) >= growth * distance(p, box) at points outside its box, in double.
void check_module_bounds(const Module& m, std::uint32_t seed, Violation& v, const std::string& what) {
  std::vector<Bounds> bounds = shape_bounds(m);
  std::mt19937 rng(seed);
  for (int setting = 0; setting < 2; ++setting) {
    auto params = random_params(m, rng);
    for (NodeId id = 0; id < m.size(); ++id) {
      const Bounds& b = bounds[id];
      if (!m.node(id).is_shape || !b.any_side()) continue;
      Module sub = m;
      sub.root = id;
      Evaluator<double> e(sub, params, false);
      double size = 1;
      for (int a = 0; a < 3; ++a)
        for (double s : {b.lo[a], b.hi[a]})
          if (std::isfinite(s)) size = std::max(size, std::fabs(s));
      // How far the value falls below growth * distance, relative to the tolerance: 1e-9 of the
      // magnitudes, as the rules are exact in real arithmetic and the evaluator is double (a wrong
      // rule misses by a sizeable fraction of the distance). Inside the box: nothing to hold.
      auto shortfall = [&](const glm::dvec3& p) {
        double dist = b.distance({p.x, p.y, p.z});
        if (!(dist > 0)) return -kInf;
        double tol = 1e-9 * (size + glm::length(p));
        return (b.growth * dist - e.distance({p.x, p.y, p.z})) / tol;
      };
      auto check = [&](const glm::dvec3& p, const char* how) {
        double value = e.distance({p.x, p.y, p.z}), need = b.growth * b.distance({p.x, p.y, p.z});
        ++v.checked;
        if (!(shortfall(p) <= 1) && ++v.failed == 1)
          v.first = what + " node %" + std::to_string(id) + " (" + kind_info(m.node(id).kind()).op + ") at (" +
                    std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ", " + how + "): value " +
                    std::to_string(value) + " < " + std::to_string(need) + "\n" + print_module(m);
      };
      std::vector<std::pair<double, glm::dvec3>> worst;
      for (const auto& p : points_outside(b, rng, 60, 0.5 * size)) {
        check(p, "sampled");
        worst.push_back({shortfall(p), p});
      }
      // Sixty points rarely land where a rule is tightest (a displace's box needs the child near
      // growth x distance where the sines' product is -1): from the worst two, a local ascent on
      // the shortfall, with steps from a tenth of the box's size down to 1e-5 of it.
      std::partial_sort(worst.begin(), worst.begin() + std::min<std::ptrdiff_t>(2, std::ssize(worst)), worst.end(),
                        [](const auto& x, const auto& y) { return x.first > y.first; });
      for (std::size_t i = 0; i < std::min<std::size_t>(2, worst.size()); ++i) {
        check(ascend(shortfall, worst[i].second, 0.1 * size, 1e-5 * size, 300), "ascended");
        ++v.ascents;
      }
    }
  }
}

Module compiled(const json& scene) { return optimize(lower_scene(scene_from(scene.dump()))); }

// The sample scene with its (first) child an ellipsoid of growth 1/4, moved off the origin: a rule
// that grows a box by an offset must divide it by the child's growth, which a child of growth 1
// cannot tell. Null for a kind without children.
json with_slow_child(json scene) {
  json slow = {{"op", "translate"}, {"offset", {0.2, 0.1, 0.0}}, {"child", {{"op", "ellipsoid"}, {"radii", {0.3, 1.2, 0.3}}}}};
  json& root = scene["root"];
  if (root.contains("child")) root["child"] = slow;
  else if (root.contains("children")) root["children"][0] = slow;
  else return nullptr;
  return scene;
}

}  // namespace

TEST_CASE("every node kind's box holds at sampled points outside it") {
  Violation v;
  std::size_t bounded_primitives = 0, slow_children = 0;
  for (const auto& kind : catalogue()) {
    if (kind.category == Category::Iterate) continue;  // expanded before the IR
    for (int variant = 0; variant < variant_count(kind); ++variant) {
      Module m = compiled(sample_scene(kind, variant));
      check_module_bounds(m, static_cast<std::uint32_t>(variant + 7), v, kind.op);
      if (kind.category == Category::Primitive && scene_bounds(m).bounded_all()) ++bounded_primitives;
      json slow = with_slow_child(sample_scene(kind, variant));
      if (slow.is_null()) continue;
      check_module_bounds(compiled(slow), static_cast<std::uint32_t>(variant + 70), v, kind.op + " over an ellipsoid");
      ++slow_children;
    }
  }
  INFO(v.first);
  CHECK(v.failed == 0);
  CHECK(v.checked > 5000);
  CHECK(v.ascents > 500);
  CHECK(slow_children > 20);  // every kind with a child
  // The rules give boxes, not just "unbounded": every primitive but the plane has a finite one.
  CHECK(bounded_primitives >= kind_names().size() / 4);
}

TEST_CASE("random graphs' boxes hold at every node") {
  Violation v;
  std::size_t finite = 0;
  RandomSceneOptions options;  // as sdfc fuzz draws them: long unions and arrays now and then
  options.long_list_probability = 0.04;
  options.long_array_probability = 0.3;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    Module m = compiled(random_scene(seed, seed % 2 ? RandomSceneOptions{} : options));
    check_module_bounds(m, static_cast<std::uint32_t>(seed), v, "random scene " + std::to_string(seed));
    finite += scene_bounds(m).any_side();
  }
  INFO(v.first);
  CHECK(v.failed == 0);
  CHECK(v.checked > 20000);
  CHECK(v.ascents > 500);
  CHECK(finite > 20);  // the generator's scenes are often bounded
}

TEST_CASE("boxes of simple shapes are tight") {
  auto box_of = [](const std::string& root, const std::string& params = "{}") {
    return scene_bounds(compiled(json::parse(R"({"version": 1, "params": )" + params + R"(, "root": )" + root + "}")));
  };
  Bounds s = box_of(R"({"op": "translate", "offset": [1, 2, 3], "child": {"op": "sphere", "radius": 2}})");
  CHECK(s.lo == std::array<double, 3>{-1, 0, 1});
  CHECK(s.hi == std::array<double, 3>{3, 4, 5});
  CHECK(s.growth == 1);
  // A uniform radius contributes its maximum.
  Bounds u = box_of(R"({"op": "sphere", "radius": {"param": "r"}})", R"({"r": {"type": "float", "default": 1, "min": 0, "max": 3}})");
  CHECK(u.hi == std::array<double, 3>{3, 3, 3});
  // A floor: solid below y = -1, bounded above only.
  Bounds f = box_of(R"({"op": "plane", "normal": [0, 2, 0], "offset": -1})");
  CHECK(f.hi[1] == -1);
  CHECK(!std::isfinite(f.lo[1]));
  CHECK(!std::isfinite(f.hi[0]));
  // The ellipsoid's bound grows at min(r) / max(r) of the distance.
  Bounds e = box_of(R"({"op": "ellipsoid", "radii": [1, 4, 2]})");
  CHECK(e.hi == std::array<double, 3>{1, 4, 2});
  CHECK(e.growth == Approx(0.25));
  // Subtraction lies inside its first child; a smooth union of two grows by k / 4.
  Bounds d = box_of(R"({"op": "subtraction", "children": [{"op": "box", "half_size": [1, 1, 1]}, {"op": "sphere", "radius": 5}]})");
  CHECK(d.hi == std::array<double, 3>{1, 1, 1});
  Bounds b = box_of(R"({"op": "smooth_union", "k": 0.4, "children": [{"op": "sphere", "radius": 1},
                       {"op": "translate", "offset": [3, 0, 0], "child": {"op": "sphere", "radius": 1}}]})");
  CHECK(b.hi[0] == Approx(4.1));
  CHECK(b.lo[1] == Approx(-1.1));
  // Infinite repetition is unbounded on its repeated axes only.
  Bounds r = box_of(R"({"op": "repeat", "period": [2, 0, 0], "child": {"op": "sphere", "radius": 0.5}})");
  CHECK(!std::isfinite(r.hi[0]));
  CHECK(r.hi[1] == 0.5);
  // Instances take the hull of their positions.
  Bounds i = box_of(R"({"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": 1}})",
                    R"({"pts": {"type": "vec3_array", "static": true, "default": [[0, 0, 0], [4, 1, -2]]}})");
  CHECK(i.lo == std::array<double, 3>{-1, -1, -3});
  CHECK(i.hi == std::array<double, 3>{5, 2, 1});
}

TEST_CASE("huge and unbounded scenes get no culling that cannot be proven") {
  // A box past 1e30 counts as unbounded (its float spelling would overflow).
  Bounds huge = scene_bounds(compiled(json::parse(R"({"version": 1, "root": {"op": "sphere", "radius": 1e31}})")));
  CHECK(!huge.any_side());
  // An exponential smooth union blends every child everywhere: no plan.
  json exp_union = {{"version", 1}, {"root", {{"op", "smooth_union"}, {"k", 0.3}, {"kernel", "exponential"}, {"children", json::array()}}}};
  for (int i = 0; i < 5; ++i)
    exp_union["root"]["children"].push_back({{"op", "translate"}, {"offset", {3 * i, 0, 0}}, {"child", {{"op", "sphere"}, {"radius", 1}}}});
  CHECK(plan_culling(compiled(exp_union)).culled_unions() == 0);
  exp_union["root"]["kernel"] = "cubic";
  CHECK(plan_culling(compiled(exp_union)).culled_unions() == 1);
}

namespace {

template <typename T>
void require_identical_culled(const Module& m, const std::vector<glm::dvec3>& points) {
  Evaluator<T> culled(m, {}, true), plain(m, {}, false);
  std::size_t differ = 0;
  for (const auto& p : points) {
    typename Evaluator<T>::vec3 q(static_cast<T>(p.x), static_cast<T>(p.y), static_cast<T>(p.z));
    differ += !(culled.distance(q) == plain.distance(q));
  }
  CHECK(differ == 0);
}

}  // namespace

TEST_CASE("culled unions of exact children and polynomial smooth unions give the unculled value") {
  for (const char* op : {"union", "smooth_union"}) {
    for (const char* kernel : {"quadratic", "cubic"}) {
      Module m = compiled(scattered_union(op, 300, 5, kernel));
      INFO(op << " " << kernel);
      REQUIRE(plan_culling(m).culled_unions() == 1);
      auto pts = random_points(9, 3000, 25.0);
      // Double: identical everywhere (the padding covers double rounding many times over).
      require_identical_culled<double>(m, pts);
      // Float: identical near the scene, where the box padding exceeds the children's rounding.
      require_identical_culled<float>(m, pts);
    }
  }
}

TEST_CASE("a culled union evaluates its far children's boxes and not the children") {
  // 1000 primitives written out (no tables): the generated code tests boxes before children,
  // nested, and every child appears once.
  Scene s = scene_from(scattered_union("union", 1000, 3).dump());
  CompileOptions written;
  written.tables = false;
  CompileOutput culled = compile_scene(s, written, "u.json");
  CompileOptions off;
  off.cull = false;
  CompileOutput plain = compile_scene(s, off, "u.json");
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(count(culled.glsl, "if (sdfc_box_distance(") > 500);
  CHECK(count(plain.glsl, "sdfc_box_distance") == 0);
  CHECK(count(culled.glsl, "= min(") == 999);
}

TEST_CASE("compile --stats prints the box and the uniforms JSON carries it") {
  // Under the system's temporary folder, not the working directory (a run from the source tree left
  // bounds_cli_test/ there, and it was committed: issue 26).
  const std::string dir = (std::filesystem::temp_directory_path() / ("sdfc-bounds-cli-" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  {
    std::FILE* f = std::fopen((dir + "/s.json").c_str(), "w");
    REQUIRE(f);
    std::fputs(R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
      {"op": "translate", "offset": [3, 0, 0], "child": {"op": "box", "half_size": [1, 2, 1]}},
      {"op": "plane", "offset": -1}]}})", f);
    std::fclose(f);
  }
  RunResult r = run_sdfc("compile " + dir + "/s.json --stats --uniforms " + dir + "/u.json");
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("bounds of the scene: [-inf, -inf, -inf] to [inf, 2, inf]") != std::string::npos);
  CHECK(r.err.find("culling: 1 unions culled") != std::string::npos);
  json u = json::parse(read_text(dir + "/u.json"));
  CHECK(u["bounds"]["max"][1] == 2.0);
  CHECK(u["bounds"]["min"][0].is_null());
  RunResult off = run_sdfc("compile " + dir + "/s.json --stats --no-cull");
  CHECK(off.err.find("culling: off") != std::string::npos);
  CHECK(off.out.find("sdfc_box_distance") == std::string::npos);
  CHECK(r.out.find("sdfc_box_distance") != std::string::npos);
}

TEST_CASE("culled instances give the unculled value for spheres in a union and a smooth union") {
  // Up to the array limit, positions in the runtime's spatial order (as physics uploads them).
  for (const char* combine : {"union", "smooth_union"}) {
    for (std::size_t n : {16u, 100u, 1024u}) {
      std::mt19937 rng(static_cast<unsigned>(n));
      std::uniform_real_distribution<double> u(-8, 8);
      std::vector<double> raw;
      for (std::size_t i = 0; i < 3 * n; ++i) raw.push_back(u(rng));
      json positions = json::array();
      for (std::size_t i : spatial_order(raw)) positions.push_back({raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]});
      json scene = {{"version", 1},
                    {"params", {{"balls", {{"type", "vec3_array"}, {"max_count", 1024}, {"default", positions}}},
                                {"k", {{"type", "float"}, {"default", 0.6}, {"min", 0}, {"max", 2}}}}},
                    {"root", {{"op", "instances"}, {"positions", "balls"}, {"combine", combine}, {"k", {{"param", "k"}}},
                              {"child", {{"op", "sphere"}, {"radius", 0.5}}}}}};
      Module m = compiled(scene);
      INFO(combine << " of " << n);
      REQUIRE(plan_culling(m).culled_instances() == 1);
      auto pts = random_points(3, 2000, 10.0);
      require_identical_culled<double>(m, pts);
      require_identical_culled<float>(m, pts);
    }
  }
}
