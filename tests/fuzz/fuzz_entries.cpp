#include "fuzz_entries.h"

#include <cmath>
#include <exception>
#include <vector>

#include "check/differential.h"
#include "check/random_scene.h"
#include "check/sample_points.h"
#include "driver.h"
#include "eval/eval.h"
#include "glsl/targets.h"
#include "passes/pass.h"

namespace sdfc::fuzz {

namespace {

constexpr const char* kSourceName = "fuzz.json";

// FNV-1a: a stable hash of the input, so the variant an input picks is the same on every replay.
std::uint64_t input_hash(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 0x100000001b3ull;
  return h;
}

// A rejection must say why: at least one error, each with its file and a sentence.
std::string check_rejection(const DiagnosticSink& sink) {
  if (!sink.has_errors()) return "input rejected without an error diagnostic";
  for (const Diagnostic& d : sink.all()) {
    if (d.message.empty()) return "a diagnostic with no message: " + d.format();
    if (d.file != kSourceName) return "a diagnostic names file '" + d.file + "', not " + kSourceName + ": " + d.format();
    if (d.format().find(d.message) == std::string::npos) return "a diagnostic's text lost its message: " + d.format();
  }
  return "";
}

// Runs `body`; an exception out of it is a finding (the stages after validation have no user errors).
template <typename F>
std::string guarded(const char* stage, F&& body) {
  try {
    body();
    return "";
  } catch (const InternalError& e) {
    return std::string(stage) + ": " + e.what();
  } catch (const std::exception& e) {
    return std::string(stage) + ": exception: " + e.what();
  } catch (const InputRejected&) {
    return std::string(stage) + ": InputRejected escaped after validation accepted the scene";
  } catch (...) {
    return std::string(stage) + ": unknown exception";
  }
}

bool looks_like_json(const std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    char c = static_cast<char>(data[i]);
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') continue;
    return c == '{';
  }
  return false;
}

// A recipe's byte i (or `fallback` past the end) as a fraction in [0, 1].
double recipe_fraction(const std::uint8_t* data, std::size_t size, std::size_t i, double fallback) {
  return i < size ? data[i] / 255.0 : fallback;
}

nlohmann::json recipe_scene(const std::uint8_t* data, std::size_t size) {
  std::uint64_t seed = 0;
  for (std::size_t i = 0; i < 8 && i < size; ++i) seed |= std::uint64_t{data[i]} << (8 * i);
  RandomSceneOptions o;
  // At most the generator's defaults (depth 5, 3 children), as `sdfc fuzz` draws: deeper and wider
  // graphs grow as children^depth and cost the fuzzer its speed, not its reach (the compile target
  // takes any size).
  o.max_depth = size > 8 ? 1 + data[8] % 5 : o.max_depth;
  o.max_children = size > 9 ? 1 + data[9] % 3 : o.max_children;
  o.share_probability = recipe_fraction(data, size, 10, o.share_probability);
  o.param_probability = recipe_fraction(data, size, 11, o.param_probability);
  o.edge_probability = recipe_fraction(data, size, 12, o.edge_probability);
  o.long_list_probability = 0.05 * recipe_fraction(data, size, 13, 0.0);
  o.long_array_probability = 0.5 * recipe_fraction(data, size, 14, 0.0);
  return random_scene(seed, o);
}

std::vector<double> evaluate_float(const Module& m, const std::vector<glm::dvec3>& points) {
  Evaluator<float> e(m);
  std::vector<cpu::V3<float>> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  std::vector<float> out(points.size());
  e.distances(pts.data(), pts.size(), out.data());
  return {out.begin(), out.end()};
}

std::string point_text(const glm::dvec3& p) {
  return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
}

// Holds the float evaluation of `tested_ir` to the double evaluation of `reference` at `points`,
// under the budget of the IR the float evaluator walks (as `sdfc check` does): "" or what failed.
std::string compare(const Module& reference, const Module& tested_ir, const std::vector<glm::dvec3>& points,
                    const std::string& name) {
  std::vector<double> tested = evaluate_float(tested_ir, points);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (std::isnan(tested[i])) return name + ": NaN in float at the finite point " + point_text(points[i]);
  // A NaN or infinity in the reference fails the comparison too (compare_to_reference counts it).
  DifferentialReport r = compare_to_reference(reference, tested_ir, points, tested, name);
  // A wrong value is a finding; an input whose points float cannot resolve at all (fewer than
  // kMinComparedShare compared, which sdfc check fails) is not the code's defect, only an input the
  // fuzzer learns nothing from: it passes here, as sdfc fuzz draws such a graph again.
  return r.outside == 0 ? "" : name + " outside the tolerance policy\n" + r.summary();
}

}  // namespace

Outcome compile_one(const std::uint8_t* data, std::size_t size) {
  Outcome out;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  DiagnosticSink sink(kSourceName);
  Scene scene;
  bool loaded = false;
  out.finding = guarded("read and validate", [&] { loaded = load_scene_text(bytes, sink, scene); });
  if (!out.ok()) return out;
  if (!loaded) {
    out.finding = check_rejection(sink);
    return out;
  }
  if (sink.has_errors()) {
    out.finding = "scene accepted with errors: " + sink.format_all();
    return out;
  }
  out.verdict = Verdict::Accepted;
  std::uint64_t h = input_hash(data, size);
  // Every target's snippet, optimized: compile_scene validates each with glslang in a harness.
  for (const std::string& name : target_names()) {
    Target t{};
    if (!parse_target(name, t)) {
      out.finding = "target_names() lists '" + name + "', which parse_target rejects";
      return out;
    }
    CompileOptions o;
    o.target = t;
    out.finding = guarded(("compile " + name).c_str(), [&] {
      CompileOutput c = compile_scene(scene, o, kSourceName);
      verify_module(c.module, "the pipeline");
      if (c.glsl.find("float sceneSDF(vec3 p)") == std::string::npos)
        throw InternalError("the " + name + " snippet defines no sceneSDF");
      (void)print_module(c.module);
      (void)uniforms_json(c.uniforms, t, scene_lipschitz(c.module), scene_bounds(c.module));
    });
    if (!out.ok()) return out;
  }
  // For one valid input in four (by the input's hash), a variant more: a full shader (some with
  // SPIR-V), with or without the optimizer and culling, shaded or the heat map. Not for every input:
  // glslang on a full shader costs more than the rest of the pipeline, and the fuzzer's speed is its
  // reach.
  if ((h & 3) != 0) return out;
  CompileOptions o;
  std::vector<std::string> names = target_names();
  parse_target(names[h % names.size()], o.target);
  o.full_shader = true;
  o.optimize = ((h >> 8) & 1) == 0;
  o.cull = ((h >> 9) & 1) == 0;
  o.mode = ((h >> 10) & 1) ? RenderMode::Heatmap : RenderMode::Shaded;
  o.spirv = o.target == Target::Vulkan450 && ((h >> 11) & 1);
  out.finding = guarded("full shader", [&] {
    CompileOutput c = compile_scene(scene, o, kSourceName);
    verify_module(c.lowered, "lowering");
    if (o.spirv && c.spirv.empty()) throw InternalError("no SPIR-V for a vulkan450 full shader");
  });
  if (!out.ok()) out.finding += std::string(" (variant: full shader for ") + target_name(o.target) +
                                (o.optimize ? "" : ", --no-opt") + (o.cull ? "" : ", --no-cull") +
                                (o.mode == RenderMode::Heatmap ? ", heat map" : "") + (o.spirv ? ", SPIR-V" : "") + ")";
  return out;
}

std::string eval_scene_text(const std::uint8_t* data, std::size_t size) {
  if (looks_like_json(data, size)) return std::string(reinterpret_cast<const char*>(data), size);
  try {
    return recipe_scene(data, size).dump(2);
  } catch (...) {
    return "";
  }
}

Outcome eval_one(const std::uint8_t* data, std::size_t size) {
  Outcome out;
  std::string bytes;
  if (looks_like_json(data, size)) {
    bytes.assign(reinterpret_cast<const char*>(data), size);
  } else {
    out.finding = guarded("random_scene", [&] { bytes = recipe_scene(data, size).dump(); });
    if (!out.ok()) return out;
  }
  DiagnosticSink sink(kSourceName);
  Scene scene;
  bool loaded = false;
  out.finding = guarded("read and validate", [&] { loaded = load_scene_text(bytes, sink, scene); });
  if (!out.ok()) return out;
  if (!loaded) {
    out.finding = check_rejection(sink);
    // random_scene promises valid scenes: a recipe's scene that fails validation is a finding.
    if (out.ok() && !looks_like_json(data, size)) out.finding = "random_scene made an invalid scene:\n" + sink.format_all();
    return out;
  }
  out.verdict = Verdict::Accepted;
  out.finding = guarded("evaluate", [&] {
    Module lowered = lower_scene(scene);
    Module optimized = optimize(lowered);
    PointSet pts = check_points(optimized, 64, input_hash(data, size));
    std::string f = compare(optimized, optimized, pts.points, "float interpreter");
    if (f.empty()) f = compare(optimized, lowered, pts.points, "unoptimized float interpreter");
    if (!f.empty()) throw InternalError(f);
  });
  return out;
}

}  // namespace sdfc::fuzz
