#include "gl/shader_check.h"

#include "check/random_scene.h"
#include "check/sample_points.h"
#include "check/shrink.h"
#include "driver.h"
#include "eval/eval.h"
#include "gl/distance_evaluator.h"

#include <cmath>
#include <limits>
#include <optional>
#include "support/float_format.h"

namespace sdfc::gl {

namespace {
std::vector<double> evaluate_float(const Module& m, const std::vector<glm::dvec3>& points) {
  Evaluator<float> e(m);
  std::vector<cpu::V3<float>> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  std::vector<float> out(points.size());
  e.distances_parallel(pts.data(), pts.size(), out.data());
  return {out.begin(), out.end()};
}
}  // namespace

bool renderer_runs_loops(const HeadlessContext& ctx, double loop_iterations) {
  return loop_iterations <= kLlvmpipeLoopLimit || !ctx.is_llvmpipe();
}

double sdf_calls_before_cut(const HeadlessContext& ctx, double loop_iterations) {
  if (!ctx.is_llvmpipe()) return std::numeric_limits<double>::infinity();
  return std::floor(kLlvmpipeLoopLimit / (loop_iterations + 1.0));
}

int march_steps_before_cut(const HeadlessContext& ctx, double loop_iterations, int max_steps) {
  const double steps = sdf_calls_before_cut(ctx, loop_iterations);
  return steps < max_steps ? static_cast<int>(steps) : 0;
}

ShaderCheck check_scene(HeadlessContext& ctx, const Scene& scene, const std::vector<glm::dvec3>& points) {
  return check_compiled(ctx, compile_for_check(scene), points);
}

CompileOutput compile_for_check(const Scene& scene) { return compile_scene(scene, CompileOptions{}, "check"); }

ShaderCheck check_compiled(HeadlessContext& ctx, const CompileOutput& compiled, const std::vector<glm::dvec3>& points) {
  std::vector<glm::vec3> fpts;
  fpts.reserve(points.size());
  for (const auto& p : points) fpts.push_back(glm::vec3(p));
  ShaderCheck r;
  const std::string shader_name = "shader (" + ctx.renderer() + ")";
  if (renderer_runs_loops(ctx, compiled.loop_iterations)) {
    DistanceEvaluator gpu(ctx, compiled.glsl, compiled.uniforms);
    std::vector<float> shader_values = gpu.evaluate(fpts);
    r.shader = compare_to_reference(compiled.module, points, {shader_values.begin(), shader_values.end()}, shader_name);
  } else {
    r.shader.tested_name = shader_name;
    r.shader_not_run = shader_name + " not run: its loops may need " + shortest_double(compiled.loop_iterations) +
                       " passes per point, and llvmpipe ends an invocation's loops after 65535 in all (Mesa's "
                       "LP_MAX_TGSI_LOOP_ITERATIONS), so its values would not be the scene's; check it on a GPU "
                       "(spec/tolerance.md, \"Renderer limits\")";
  }
  r.float_interpreter = compare_to_reference(compiled.module, points, evaluate_float(compiled.module, points), "float interpreter");
  // Each comparison's budget follows the IR that evaluator runs: the unoptimized interpreter walks the
  // lowered IR (a chain of 200 translates, folded into one by the optimizer, is 200 nodes there).
  r.unoptimized = compare_to_reference(compiled.module, compiled.lowered, points, evaluate_float(compiled.lowered, points),
                                       "unoptimized float interpreter");
  if (uses_colour(compiled.module) && r.shader_not_run.empty()) {
    DistanceEvaluator colours(ctx, compiled.glsl, compiled.uniforms, FieldOutput::Colour);
    std::vector<glm::vec3> shader_colours = colours.evaluate_colours(fpts);
    r.shader_colours = compare_colours(compiled.module, points, {shader_colours.begin(), shader_colours.end()},
                                       "shader (" + ctx.renderer() + ")");
    r.float_colours = compare_colours(compiled.module, points, float_colours(compiled.module, points), "float interpreter");
  }
  return r;
}

std::string ShaderCheck::text() const {
  std::string s;
  if (!shader_not_run.empty()) s += shader_not_run + "\n  NOT CHECKED\n";
  for (const DifferentialReport* d : {&shader, &float_interpreter, &unoptimized})
    if (d != &shader || shader_not_run.empty()) s += d->summary() + "\n  " + (d->ok() ? "PASS" : "FAIL") + "\n";
  for (const ColourReport* c : {&shader_colours, &float_colours})
    if (c->points) s += c->summary() + "\n  " + (c->ok() ? "PASS" : "FAIL") + "\n";
  return s;
}

bool ShaderCheck::any_outside() const {
  return shader.outside || float_interpreter.outside || unoptimized.outside || shader_colours.outside || float_colours.outside;
}

std::string ShaderCheck::too_few_compared() const {
  std::string names;
  auto add = [&](bool few, const std::string& name) {
    if (few) names += (names.empty() ? "" : ", ") + name;
  };
  for (const DifferentialReport* d : {&shader, &float_interpreter, &unoptimized})
    if (d != &shader || shader_not_run.empty()) add(!d->enough_compared(), d->tested_name);
  for (const ColourReport* c : {&shader_colours, &float_colours}) add(!c->enough_compared(), c->tested_name + " colours");
  return names;
}

namespace {

// The scene compiled for the check, or null (with why in *failure) when the compiler throws; null
// and no failure for a scene validation rejects (a shrink candidate), its diagnostics in *rejected.
std::optional<CompileOutput> compiled_for_check(const nlohmann::json& scene_json, std::string* failure,
                                                std::string* rejected = nullptr) {
  DiagnosticSink sink("fuzz.json");
  Scene scene;
  if (!load_scene_text(scene_json.dump(), sink, scene)) {
    if (rejected) *rejected = sink.format_all();
    return std::nullopt;
  }
  try {
    return compile_for_check(scene);
  } catch (const std::exception& e) {
    *failure = std::string("exception: ") + e.what();
    return std::nullopt;
  }
}

// The failure of a check that compared too few points starts so (fuzz_graph draws such a graph again).
constexpr const char* kTooFewCompared = "too few points compared: ";

// "" when the compiled scene passes; otherwise what failed.
std::string failure_of(HeadlessContext& ctx, const CompileOutput& compiled, std::size_t points, std::uint64_t seed) {
  try {
    PointSet pts = check_points(compiled.module, points, seed);
    ShaderCheck r = check_compiled(ctx, compiled, pts.points);
    for (const DifferentialReport* d : {&r.shader, &r.float_interpreter, &r.unoptimized})
      if (d->outside) return d->tested_name + " outside the budget\n" + d->summary();
    for (const ColourReport* c : {&r.shader_colours, &r.float_colours})
      if (c->outside) return c->tested_name + " colours outside the tolerance\n" + c->summary();
    if (!r.shader_not_run.empty()) return "not run: " + r.shader_not_run;
    if (const std::string few = r.too_few_compared(); !few.empty())
      return std::string(kTooFewCompared) + few + "\n" + r.text();
  } catch (const std::exception& e) {
    return std::string("exception: ") + e.what();
  }
  return "";
}

// The same for a scene as JSON. Invalid scenes (a shrink candidate) count as passing.
std::string failure_of(HeadlessContext& ctx, const nlohmann::json& scene_json, std::size_t points, std::uint64_t seed) {
  std::string failure;
  std::optional<CompileOutput> compiled = compiled_for_check(scene_json, &failure);
  return compiled ? failure_of(ctx, *compiled, points, seed) : failure;
}

// The first words of a failure: the comparison (or "exception"), so shrinking keeps the same kind.
std::string failure_kind(const std::string& failure) { return failure.substr(0, failure.find(" outside")).substr(0, 40); }

}  // namespace

FuzzOutcome fuzz_graph(HeadlessContext& ctx, std::uint64_t seed, std::size_t points, bool shrink) {
  FuzzOutcome out;
  out.seed = seed;
  // Long unions and arrays now and then, so that culled hierarchies and instance groups are fuzzed.
  RandomSceneOptions options;
  options.long_list_probability = 0.04;
  options.long_array_probability = 0.3;
  // A graph whose shader needs more loop passes per point than the renderer runs (nested instances
  // of long arrays: 29 x 34 x 56 copies at seed 40811) cannot be checked on it: draw again, from
  // seeds derived from this one, so that every graph reported was checked.
  // Each graph is compiled once: the draw reads its loop bound, the check runs it.
  // Likewise a graph whose field float cannot resolve at most of its points (a check that compared
  // fewer than kMinComparedShare of them has held nothing): drawn again, and past 16 draws a failure.
  for (std::uint64_t attempt = 0;; ++attempt) {
    out.scene = random_scene(seed + attempt * 0x9e3779b97f4a7c15ull, options);
    std::string failure, rejected;
    std::optional<CompileOutput> compiled = compiled_for_check(out.scene, &failure, &rejected);
    if (!compiled) {
      // The generator draws valid scenes only: one that validation rejects is a defect of ours.
      out.failure = failure.empty() ? "generator: internal error: random_scene made an invalid scene:\n" + rejected : failure;
      break;
    }
    // Past 16 draws the check says why it could not run the shader or compared too little.
    const bool last = attempt == 15;
    if (!last && !renderer_runs_loops(ctx, compiled->loop_iterations)) continue;
    out.failure = failure_of(ctx, *compiled, points, seed);
    if (last || out.failure.rfind(kTooFewCompared, 0) != 0) break;
  }
  out.ok = out.failure.empty();
  // A shader the renderer cannot run is not a defect to shrink (and a smaller graph runs), nor is an
  // invalid scene (the shrinker takes valid scenes only), nor a graph that compared too little.
  if (!out.ok && shrink && out.failure.rfind("not run: ", 0) != 0 && out.failure.rfind("generator: ", 0) != 0 &&
      out.failure.rfind(kTooFewCompared, 0) != 0) {
    std::string kind = failure_kind(out.failure);
    out.minimal = shrink_scene(out.scene, [&](const nlohmann::json& candidate) {
      std::string f = failure_of(ctx, candidate, points, seed);
      return !f.empty() && failure_kind(f) == kind;
    }, 2000);
    out.failure = failure_of(ctx, out.minimal, points, seed);
  }
  return out;
}

}  // namespace sdfc::gl
