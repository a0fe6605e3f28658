#include "gl/shader_check.h"

#include "driver.h"
#include "eval/eval.h"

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

ShaderCheck check_scene(HeadlessContext& ctx, const Scene& scene, const std::vector<glm::dvec3>& points) {
  CompileOptions options;  // glsl410 snippet: exactly what users get
  CompileOutput compiled = compile_scene(scene, options, "check");
  DistanceEvaluator gpu(ctx, compiled.glsl, compiled.uniforms);
  std::vector<glm::vec3> fpts;
  fpts.reserve(points.size());
  for (const auto& p : points) fpts.push_back(glm::vec3(p));
  std::vector<float> shader_values = gpu.evaluate(fpts);
  ShaderCheck r;
  r.shader = compare_to_reference(compiled.module, points, {shader_values.begin(), shader_values.end()},
                                  "shader (" + ctx.renderer() + ")");
  r.float_interpreter = compare_to_reference(compiled.module, points, evaluate_float(compiled.module, points), "float interpreter");
  r.unoptimized = compare_to_reference(compiled.module, points, evaluate_float(compiled.lowered, points), "unoptimized float interpreter");
  return r;
}

}  // namespace sdfc::gl
