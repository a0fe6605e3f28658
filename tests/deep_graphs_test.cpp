// Graphs as deep as the format allows (spec/diagnostics.md: 1,000 levels, through named nodes; the
// JSON's 512 levels of nesting for inline nodes), run through every stage (read, validate, lower,
// optimize or not, bounds, Lipschitz, culling plans, emit, glslang, the IR printer, the evaluators
// and the tolerance budget) on a thread with a small stack, and checked against closed forms. No
// stage may recurse once per graph level on the native stack (support/task.h).
#include <catch2/catch.hpp>
#include <pthread.h>

#include <cmath>
#include <exception>
#include <functional>
#include <sstream>

#include "check/differential.h"
#include "check/shrink.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

// The stacks the deep scenes run on. No stage of ours uses stack in proportion to the depth (a graph
// level costs heap: support/task.h); what is left is glibc's and glslang's own use:
//  - the whole pipeline, glslang's validation of the generated code included, on 256 KiB: a quarter
//    of the 1 MiB other platforms give threads, 1/32 of Linux's default 8 MiB. glslang's bison
//    parser keeps its parse stacks on the native stack (a RelWithDebInfo build needs about 80 KiB;
//    sanitizer builds grow every frame), and glibc carves the thread's static TLS out of the size;
//  - our stages alone (read, validate, lower, optimize, analyses, emit, print, evaluate), without
//    glslang, on 64 KiB. They ran at depth 1,000 on 20 KiB in a RelWithDebInfo build (below that,
//    glibc's lazy symbol binding, which saves the vector registers on the stack, does not fit);
//    64 KiB leaves room for debug builds' larger frames.
//  Under AddressSanitizer every frame is several times larger (each local its own slot and
//  redzones): the emitter's per-kind coroutine body alone takes most of 64 KiB there, though the
//  native stack holds only the driver and one coroutine (support/task.h). Sanitized builds get 4
//  times the sizes; the normal build holds the stages to the sizes above.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kSanitizerStackScale = 4;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr std::size_t kSanitizerStackScale = 4;
#else
constexpr std::size_t kSanitizerStackScale = 1;
#endif
#else
constexpr std::size_t kSanitizerStackScale = 1;
#endif
constexpr std::size_t kSmallStack = 256 * 1024 * kSanitizerStackScale;
constexpr std::size_t kTinyStack = 64 * 1024 * kSanitizerStackScale;

// Runs f on a thread with a stack of `bytes`, and rethrows on the caller's thread what it threw
// (Catch2's assertions are not used on that thread: results come back as values).
void on_small_stack(std::size_t bytes, const std::function<void()>& f) {
  struct Job {
    const std::function<void()>* f;
    std::exception_ptr error;
  } job{&f, nullptr};
  pthread_attr_t attr;
  REQUIRE(pthread_attr_init(&attr) == 0);
  REQUIRE(pthread_attr_setstacksize(&attr, bytes) == 0);
  pthread_t thread;
  int rc = pthread_create(
      &thread, &attr,
      [](void* arg) -> void* {
        auto* j = static_cast<Job*>(arg);
        try {
          (*j->f)();
        } catch (...) {
          j->error = std::current_exception();
        }
        return nullptr;
      },
      &job);
  pthread_attr_destroy(&attr);
  REQUIRE(rc == 0);
  REQUIRE(pthread_join(thread, nullptr) == 0);
  if (job.error) std::rethrow_exception(job.error);
}

using V = glm::dvec3;

double sphere(V p, double r) { return glm::length(p) - r; }
double box(V p, V b) {
  V q = glm::abs(p) - b;
  return glm::length(glm::max(q, V(0.0))) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
}
double ellipsoid(V p, V r) {
  double m = std::min(r.x, std::min(r.y, r.z));
  return glm::length(p * (V(m) / r)) - m;
}
double smin_quadratic(double a, double b, double k) {
  double h = std::max(k - std::fabs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}
// Rotation of vectors by `degrees` counter-clockwise about the unit `axis` (Rodrigues).
V rotated(V v, V axis, double degrees) {
  double r = degrees * M_PI / 180.0, c = std::cos(r), s = std::sin(r);
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1 - c);
}
json vec(V v) { return json::array({v.x, v.y, v.z}); }

// A deep scene: its JSON, its depth as validation counts it (a leaf is 1 level), and its field.
struct Deep {
  std::string name;
  json doc;
  std::size_t depth;
  std::function<double(V)> field;
};

// A chain of named nodes n0 -> n1 -> ... -> leaf: `link(i)` is node i without its child (the
// chain's next node is added as "child"), so the graph is `links + 1` levels deep.
json chain(std::size_t links, const std::function<json(std::size_t)>& link, json leaf) {
  json nodes = json::object();
  for (std::size_t i = 0; i < links; ++i) {
    json n = link(i);
    n["child"] = i + 1 < links ? "n" + std::to_string(i + 1) : "leaf";
    nodes["n" + std::to_string(i)] = n;
  }
  nodes["leaf"] = std::move(leaf);
  return json{{"version", 1}, {"nodes", nodes}, {"root", links ? "n0" : "leaf"}};
}

// Offsets in 1/64ths, so every partial sum is exact in float.
V offset_of(std::size_t i) { return V(double(i % 5) - 2, double(i % 3) - 1, double(i % 7) - 3) / 64.0; }
V centre_of(std::size_t i) { return V(double(i % 10), double((i / 10) % 10), double(i / 100)) * 0.75; }

Deep translate_chain(std::size_t depth) {
  std::size_t links = depth - 1;
  V sum(0.0);
  for (std::size_t i = 0; i < links; ++i) sum += offset_of(i);
  json doc = chain(links, [](std::size_t i) { return json{{"op", "translate"}, {"offset", vec(offset_of(i))}}; },
                   json{{"op", "sphere"}, {"radius", 1}});
  return {"translate chain", doc, depth, [sum](V p) { return sphere(p - sum, 1); }};
}

// Every translate by the same uniform param: the optimizer merges them into one translate by a
// chain of additions as long as the graph was deep.
Deep uniform_translate_chain(std::size_t depth) {
  std::size_t links = depth - 1;
  const V step(1.0 / 64, -1.0 / 128, 1.0 / 32);
  json doc = chain(links, [](std::size_t) { return json{{"op", "translate"}, {"offset", {{"param", "step"}}}}; },
                   json{{"op", "sphere"}, {"radius", 1}});
  doc["params"] = {{"step", {{"type", "vec3"}, {"default", vec(step)}, {"min", -1}, {"max", 1}}}};
  V sum = step * double(links);
  return {"uniform translate chain", doc, depth, [sum](V p) { return sphere(p - sum, 1); }};
}

// Rotations by a uniform angle about one axis: one rotation by the sum, whatever the order.
Deep rotate_chain(std::size_t depth) {
  std::size_t links = depth - 1;
  const V axis = glm::normalize(V(1, 2, 2));
  json doc = chain(links, [&](std::size_t) { return json{{"op", "rotate"}, {"axis", vec(V(1, 2, 2))}, {"angle", {{"param", "turn"}}}}; },
                   json{{"op", "ellipsoid"}, {"radii", {1.0, 0.5, 0.25}}});
  doc["params"] = {{"turn", {{"type", "float"}, {"default", 0.75}, {"min", -10}, {"max", 10}}}};
  double total = 0.75 * double(links);
  return {"rotate chain", doc, depth, [=](V p) { return ellipsoid(rotated(p, axis, -total), V(1, 0.5, 0.25)); }};
}

// Scales alternating 2 (a uniform) and 0.5: s * child(p / s) composed, with s their product.
Deep scale_chain(std::size_t depth) {
  std::size_t links = depth - 1;
  json doc = chain(links, [](std::size_t i) {
    return i % 2 ? json{{"op", "scale"}, {"factor", 0.5}} : json{{"op", "scale"}, {"factor", {{"param", "grow"}}}};
  }, json{{"op", "box"}, {"half_size", {1.0, 0.5, 0.25}}});
  doc["params"] = {{"grow", {{"type", "float"}, {"default", 2}, {"min", 1}, {"max", 2}}}};
  double s = std::pow(2.0, double((links + 1) / 2)) * std::pow(0.5, double(links / 2));
  return {"scale chain", doc, depth, [s](V p) { return s * box(p / s, V(1, 0.5, 0.25)); }};
}

// Translate, rotate, scale 2, mirror x, rotate, scale 0.5, ..., mapped in double as the spec says.
Deep mixed_chain(std::size_t depth) {
  std::size_t links = depth - 1;
  auto link = [](std::size_t i) -> json {
    switch (i % 6) {
      case 0: return {{"op", "translate"}, {"offset", vec(offset_of(i))}};
      case 1: return {{"op", "rotate"}, {"axis", {0, 0, 1}}, {"angle", 30}};
      case 2: return {{"op", "scale"}, {"factor", 2}};
      case 3: return {{"op", "mirror"}, {"axes", "x"}};
      case 4: return {{"op", "rotate"}, {"axis", {1, 0, 0}}, {"angle", -45}};
      default: return {{"op", "scale"}, {"factor", 0.5}};
    }
  };
  json doc = chain(links, link, json{{"op", "ellipsoid"}, {"radii", {1.0, 0.5, 0.25}}});
  auto field = [links](V p) {
    V q = p;
    double s = 1;
    for (std::size_t i = 0; i < links; ++i) {
      switch (i % 6) {
        case 0: q -= offset_of(i); break;
        case 1: q = rotated(q, V(0, 0, 1), -30); break;
        case 2: q /= 2.0, s *= 2; break;
        case 3: q.x = std::fabs(q.x); break;
        case 4: q = rotated(q, V(1, 0, 0), 45); break;
        default: q /= 0.5, s *= 0.5; break;
      }
    }
    return s * ellipsoid(q, V(1, 0.5, 0.25));
  };
  return {"mixed transform chain", doc, depth, field};
}

// Nested unions of two: u_i = union(u_{i+1}, ball_i), the last of two balls; a ball is a translated
// sphere (2 levels). The optimizer flattens them into one culled union with tables.
Deep nested_unions(std::size_t depth, bool smooth) {
  std::size_t unions = depth - 2, balls = unions + 1;
  const double k = 0.25;
  auto ball = [](std::size_t i) {
    return json{{"op", "translate"}, {"offset", vec(centre_of(i))}, {"child", {{"op", "sphere"}, {"radius", 0.3}}}};
  };
  json nodes = json::object();
  for (std::size_t i = 0; i < unions; ++i) {
    json u = smooth ? json{{"op", "smooth_union"}, {"k", k}} : json{{"op", "union"}};
    u["children"] = i + 1 < unions ? json::array({"u" + std::to_string(i + 1), ball(i)}) : json::array({ball(i), ball(i + 1)});
    nodes["u" + std::to_string(i)] = u;
  }
  json doc{{"version", 1}, {"nodes", nodes}, {"root", "u0"}};
  auto field = [=](V p) {
    auto b = [&](std::size_t i) { return sphere(p - centre_of(i), 0.3); };
    // The innermost union first: u_{last} = op(ball_last-1, ball_last), then outwards op(u, ball_i).
    double acc = smooth ? smin_quadratic(b(balls - 2), b(balls - 1), k) : std::min(b(balls - 2), b(balls - 1));
    for (std::size_t i = balls - 2; i-- > 0;) acc = smooth ? smin_quadratic(acc, b(i), k) : std::min(acc, b(i));
    return acc;
  };
  return {smooth ? "nested smooth unions" : "nested unions", doc, depth, field};
}

std::vector<Deep> deepest_scenes() {
  const std::size_t d = kMaxGraphDepth;
  return {translate_chain(d), uniform_translate_chain(d), rotate_chain(d), scale_chain(d),
          mixed_chain(d),     nested_unions(d, false),    nested_unions(d, true)};
}

std::vector<V> points_for(std::uint32_t seed) {
  std::vector<V> out{V(0.0), V(0.5, -0.25, 2.0), V(3, 3, 0.5), V(-2, 1, -1.5)};
  for (const auto& p : random_points(seed, 12, 4.0)) out.push_back(p);
  return out;
}

// What one scene gave on the small stack, checked afterwards on the test's thread.
struct Outcome {
  bool valid = false, deeper_rejected = false;
  std::string diagnostics;
  std::size_t lowered_nodes = 0, optimized_nodes = 0, lowered_lines = 0, optimized_lines = 0;
  std::vector<std::string> glsl;  // per compile: optimized or not, culled or not
  std::vector<std::string> failures;
};

template <typename T>
double as_double(const T& v) {
  if constexpr (std::is_same_v<T, Dual<double>>) return v.v;
  else return static_cast<double>(v);
}

template <typename T>
void check_evaluator(const Deep& deep, const Module& m, bool cull, const std::vector<V>& points, double tolerance,
                     const std::string& what, Outcome& out) {
  Evaluator<T> e(m, {}, cull);
  std::vector<typename Evaluator<T>::vec3> batch;
  for (const V& p : points) batch.push_back(typename Evaluator<T>::vec3(T(p.x), T(p.y), T(p.z)));
  std::vector<T> got(points.size());
  e.distances(batch.data(), batch.size(), got.data());
  for (std::size_t i = 0; i < points.size(); ++i) {
    double want = deep.field(points[i]), have = as_double(got[i]);
    if (!(std::fabs(have - want) <= tolerance * (1 + std::fabs(want)))) {
      std::ostringstream s;
      s << what << (cull ? " culled" : " unculled") << " at (" << points[i].x << ", " << points[i].y << ", " << points[i].z
        << "): " << have << ", closed form " << want;
      out.failures.push_back(s.str());
    }
  }
}

// The GLSL of a compile: compile_scene (glslang validates it), or with `glslang` false the same
// stages without the validation.
std::string compile_text(const Scene& scene, const CompileOptions& options, const std::string& name, bool glslang) {
  if (glslang) return compile_scene(scene, options, name).glsl;
  Module lowered = lower_scene(scene);
  Module m = options.optimize ? optimize(lowered) : lowered;
  RenderSettings render = scene.render_settings;
  render.cull = render.cull && options.cull;
  SceneGlsl parts = emit_scene(m, options.target, render.cull, options.tables);
  if (options.full_shader) return assemble_full_shader(parts, options.target, name, render, options.mode).text();
  return assemble_snippet(parts, options.target, name).text();
}

Outcome run_deep(const Deep& deep, bool glslang) {
  Outcome out;
  DiagnosticSink sink("deep.json");
  Scene scene;
  out.valid = load_scene_text(deep.doc.dump(), sink, scene);
  out.diagnostics = sink.format_all();
  if (!out.valid) return out;

  // One level more is over the limit.
  {
    json deeper = deep.doc;
    deeper["nodes"]["over"] = {{"op", "round"}, {"radius", 0}, {"child", deeper["root"]}};
    deeper["root"] = "over";
    DiagnosticSink s2("deeper.json");
    Scene rejected;
    out.deeper_rejected = !load_scene_text(deeper.dump(), s2, rejected) &&
                          s2.format_all().find("the scene graph is " + std::to_string(deep.depth + 1) + " nodes deep") != std::string::npos;
  }

  Module lowered = lower_scene(scene);
  Module optimized = optimize(lowered);
  out.lowered_nodes = lowered.size();
  out.optimized_nodes = optimized.size();
  auto lines = [](const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); };
  out.lowered_lines = lines(print_module(lowered));
  out.optimized_lines = lines(print_module(optimized, false));

  for (bool opt : {true, false})
    for (bool cull : {true, false}) {
      CompileOptions o;
      o.target = Target::Glsl410;
      o.optimize = opt;
      o.cull = cull;
      out.glsl.push_back(compile_text(scene, o, "deep.json", glslang));
    }
  {
    CompileOptions o;
    o.target = Target::Vulkan450;
    o.optimize = false;
    o.full_shader = true;
    out.glsl.push_back(compile_text(scene, o, "deep.json", glslang));
  }

  const std::vector<V> points = points_for(static_cast<std::uint32_t>(deep.depth + deep.name.size()));
  for (const Module* m : {&lowered, &optimized}) {
    const std::string which = m == &lowered ? "unoptimized" : "optimized";
    for (bool cull : {true, false}) {
      check_evaluator<float>(deep, *m, cull, points, 2e-3, which + " float", out);
      check_evaluator<double>(deep, *m, cull, points, 1e-9, which + " double", out);
      check_evaluator<Dual<double>>(deep, *m, cull, points, 1e-9, which + " dual", out);
    }
  }
  // The exact gradient agrees with the closed form's central differences.
  Evaluator<Dual<double>> dual(lowered);
  for (std::size_t i = 4; i < points.size(); ++i) {  // the random points: off kinks and symmetry planes
    const V& p = points[i];
    const double h = 1e-6;
    V fd((deep.field(p + V(h, 0, 0)) - deep.field(p - V(h, 0, 0))) / (2 * h),
         (deep.field(p + V(0, h, 0)) - deep.field(p - V(0, h, 0))) / (2 * h),
         (deep.field(p + V(0, 0, h)) - deep.field(p - V(0, 0, h))) / (2 * h));
    DistanceGradient g = gradient_at(dual, p);
    if (!(glm::length(g.gradient - fd) <= 1e-4)) {
      std::ostringstream s;
      s << "gradient at (" << p.x << ", " << p.y << ", " << p.z << "): (" << g.gradient.x << ", " << g.gradient.y << ", "
        << g.gradient.z << "), closed form (" << fd.x << ", " << fd.y << ", " << fd.z << ")";
      out.failures.push_back(s.str());
    }
  }
  // The float interpreter on the unoptimized IR, held to the budget of the path it walks.
  std::vector<glm::dvec3> dpoints(points.begin(), points.end());
  std::vector<double> tested;
  Evaluator<float> f(lowered);
  for (const auto& p : dpoints) tested.push_back(static_cast<double>(f.distance_at(p)));
  DifferentialReport report = compare_to_reference(optimized, lowered, dpoints, tested, "float interpreter");
  if (!report.ok()) out.failures.push_back("differential: " + report.summary());
  return out;
}

void check_outcome(const Deep& deep, const Outcome& out) {
  INFO(deep.name << "\n" << out.diagnostics);
  REQUIRE(out.valid);
  if (deep.depth == kMaxGraphDepth) CHECK(out.deeper_rejected);
  CHECK(out.lowered_lines == out.lowered_nodes + 1);
  CHECK(out.optimized_lines == out.optimized_nodes + 1);
  REQUIRE(out.glsl.size() == 5);
  for (const auto& g : out.glsl) CHECK(g.find("float sceneSDF(vec3 p)") != std::string::npos);
  for (const auto& f : out.failures) UNSCOPED_INFO(f);
  CHECK(out.failures.empty());
}

}  // namespace

TEST_CASE("scenes at the graph depth limit compile and evaluate right on a small stack") {
  for (const Deep& deep : deepest_scenes()) {
    REQUIRE(deep.depth == kMaxGraphDepth);
    Outcome out;
    on_small_stack(kSmallStack, [&] { out = run_deep(deep, true); });
    check_outcome(deep, out);
  }
}

TEST_CASE("our stages at the graph depth limit run on a 64 KiB stack") {
  for (const Deep& deep : deepest_scenes()) {
    Outcome out;
    on_small_stack(kTinyStack, [&] { out = run_deep(deep, false); });
    check_outcome(deep, out);
  }
}

TEST_CASE("the deep chains at depth 3 match their closed forms too") {
  // The closed forms themselves, on scenes small enough to trust any walk.
  for (const Deep& deep : {translate_chain(3), uniform_translate_chain(3), rotate_chain(3), scale_chain(4), mixed_chain(8),
                           nested_unions(4, false), nested_unions(4, true)}) {
    Outcome out = run_deep(deep, true);
    check_outcome(deep, out);
  }
}

TEST_CASE("inline nodes as deep as the JSON nesting limit validate and compile on a small stack") {
  // {"op": "translate", "offset": [...], "child": {...}} nests one JSON level per node: the deepest
  // inline chain the 512-level limit admits. Written out as text: nlohmann's dump() itself recurses
  // once per level.
  auto inline_chain = [](std::size_t links) {
    std::string head = "{\"version\": 1, \"root\": ", tail = "}";
    for (std::size_t i = links; i-- > 0;) {
      head += "{\"op\": \"translate\", \"offset\": " + vec(offset_of(i)).dump() + ", \"child\": ";
      tail = "}" + tail;
    }
    return head + "{\"op\": \"sphere\", \"radius\": 1}" + tail;
  };
  for (bool glslang : {true, false}) {
    std::size_t deepest = 0;
    std::string glsl;
    std::vector<std::string> failures;
    on_small_stack(glslang ? kSmallStack : kTinyStack, [&] {
      for (std::size_t links = 520; links > 400 && !deepest; --links) {
        DiagnosticSink sink("inline.json");
        Scene scene;
        if (!load_scene_text(inline_chain(links), sink, scene)) continue;
        deepest = links;
        CompileOptions o;
        o.optimize = false;
        glsl = compile_text(scene, o, "inline.json", glslang);
        Deep d = translate_chain(links + 1);
        Module lowered = lower_scene(scene);
        Evaluator<double> e(lowered);
        for (const V& p : points_for(7))
          if (!(std::fabs(e.distance_at(p) - d.field(p)) <= 1e-9)) failures.push_back("wrong distance");
      }
    });
    INFO("glslang " << glslang);
    CHECK(deepest >= 500);
    CHECK(glsl.find("float sceneSDF(vec3 p)") != std::string::npos);
    CHECK(failures.empty());
  }
}

// Issue 26: the shrinker's survey walks a scene with a stack of its own (check/shrink.cpp), and
// nlohmann's dump() recurses once per JSON level, which the reader bounds at 512 (every document sdfc
// dumps was read, or generated and shrunk from one no deeper). Both at that depth on 1 MiB, what
// other platforms give a thread (Linux's main thread has 8): dump()'s frames are nlohmann's, so this
// holds the depth bound, not our frames. Under AddressSanitizer each of its frames takes over 2 KiB
// (500 levels overflowed 1 MiB there): 8 times the size.
constexpr std::size_t kDumpStack = 1024 * 1024 * (kSanitizerStackScale > 1 ? 8 : 1);
TEST_CASE("the shrinker and dump take a scene as deep as the JSON limit on a thread's stack") {
  nlohmann::json node = {{"op", "sphere"}, {"radius", 1}};
  const std::size_t links = 500;  // 500 inline translates: the root's object and the scene's add 2 levels
  for (std::size_t i = 0; i < links; ++i) node = {{"op", "translate"}, {"offset", {0.001, 0, 0}}, {"child", node}};
  const nlohmann::json scene = {{"version", 1}, {"root", node}};
  std::string text;
  nlohmann::json shrunk;
  std::size_t candidates = 0;
  on_small_stack(kDumpStack, [&] {
    text = scene.dump();
    // A predicate that fails on every candidate but the original: the shrinker surveys the scene and
    // tries its edits (each surveyed again), and gives the scene back.
    shrunk = shrink_scene(scene, [&](const nlohmann::json& candidate) {
      ++candidates;
      return candidate == scene;
    }, 40);
  });
  CHECK(text.size() > links * 40);
  CHECK(nlohmann::json::parse(text) == scene);
  CHECK(candidates > 0);
  CHECK(shrunk == scene);
}
