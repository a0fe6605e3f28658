#pragma once
// The differential check end to end: compile a scene, run its sceneSDF on the headless GL evaluator
// and the float interpreter, and hold both against the double-precision reference.
#include <string>
#include <vector>

#include "check/differential.h"
#include "driver.h"
#include "gl/context.h"
#include "scene/scene.h"

namespace sdfc::gl {

struct ShaderCheck {
  DifferentialReport shader;             // GLSL on the GL driver vs the reference
  DifferentialReport float_interpreter;  // Evaluator<float> vs the reference
  DifferentialReport unoptimized;        // the unoptimized IR in float vs the (optimized) reference
  // A scene with colour: sceneColor on the GL driver and Evaluator<Coloured<float>> vs the double
  // reference's colours (check/differential.h). Empty reports (no points) for a scene without.
  ColourReport shader_colours, float_colours;
  // Why the shader was not run, when it was not: its loops need more passes per point than the
  // renderer runs (llvmpipe's 65,535 per invocation: glsl/loop_bound.cpp). The check then fails,
  // since nothing has held the shader to the reference.
  std::string shader_not_run;
  bool ok() const { return shader_not_run.empty() && shader.ok() && float_interpreter.ok() && unoptimized.ok() && shader_colours.ok() && float_colours.ok(); }
  // Whether a comparison found a point outside its budget or tolerance (as opposed to a check that
  // failed only for comparing too few points, or for not running the shader).
  bool any_outside() const;
  // The comparisons that compared fewer than kMinComparedShare of their points, by name ("" if none):
  // such a check fails, since it has not held those evaluations to the reference.
  std::string too_few_compared() const;
  // Every report's summary and verdict, one after another (what `sdfc check` prints).
  std::string text() const;
};

// Whether the renderer runs every loop pass the scene's shader needs per point (CompileOutput's
// loop_iterations against llvmpipe's limit; other drivers have none that we know of).
bool renderer_runs_loops(const HeadlessContext& ctx, double loop_iterations);

// A full shader on llvmpipe: each call of sceneSDF (up to `loop_iterations` passes) inside a loop of
// the shader's (the march, a shadow ray) is one pass of that loop too, so a pixel's loops pass the
// limit after floor(kLlvmpipeLoopLimit / (loop_iterations + 1)) such calls: that count, or infinity
// off llvmpipe.
double sdf_calls_before_cut(const HeadlessContext& ctx, double loop_iterations);
// The march steps past which a ray is cut short that way (sooner with normals, shadows, occlusion or
// a longer ray in the same batch of pixels) when that is below `max_steps`, else 0.
int march_steps_before_cut(const HeadlessContext& ctx, double loop_iterations, int max_steps);

// The reference is the optimized IR in double. Throws InternalError when glslang or the driver
// rejects the generated code.
ShaderCheck check_scene(HeadlessContext& ctx, const Scene& scene, const std::vector<glm::dvec3>& points);
// The scene compiled as the check runs it: the default options, the glsl410 snippet users get.
CompileOutput compile_for_check(const Scene& scene);
// The same for a scene compile_for_check compiled (to place the points from its module first).
ShaderCheck check_compiled(HeadlessContext& ctx, const CompileOutput& compiled, const std::vector<glm::dvec3>& points);

// One random graph through the whole check: points from check_points(seed), all three comparisons.
// A failure (a comparison outside the budget, or an internal error) is shrunk to a minimal scene
// that still fails the same way, when `shrink` is set.
struct FuzzOutcome {
  std::uint64_t seed = 0;
  bool ok = true;
  std::string failure;     // which comparison failed and its report, or the internal error
  nlohmann::json scene;    // the generated scene
  nlohmann::json minimal;  // the shrunk scene (set only on failure with shrinking)
};
FuzzOutcome fuzz_graph(HeadlessContext& ctx, std::uint64_t seed, std::size_t points, bool shrink);

}  // namespace sdfc::gl
