#pragma once
// One headless GL context per test process (creating one costs far more than a test). A missing
// context FAILS the calling test with the reason: CI always has llvmpipe, so no context means a
// broken setup, never a reason to skip.
#include <catch2/catch.hpp>
#include <memory>

#include "check/differential.h"
#include "driver.h"
#include "eval/eval.h"
#include "gl/context.h"
#include "gl/distance_evaluator.h"
#include "gl/image_renderer.h"
#include "gl/shader_check.h"

namespace sdfc::test {

inline gl::HeadlessContext& gl_context() {
  static std::string reason;
  static std::unique_ptr<gl::HeadlessContext> ctx = gl::HeadlessContext::create(&reason);
  INFO("no headless GL context: " << reason);
  REQUIRE(ctx != nullptr);
  return *ctx;
}

// The shader's distances for a scene at points (glsl410 snippet, exactly as compiled for users).
inline std::vector<double> shader_distances(const Scene& scene, const std::vector<glm::dvec3>& points, bool optimize = true) {
  CompileOptions o;
  o.optimize = optimize;
  CompileOutput out = compile_scene(scene, o, "test.json");
  gl::DistanceEvaluator gpu(gl_context(), out.glsl, out.uniforms);
  std::vector<glm::vec3> f;
  for (const auto& p : points) f.push_back(glm::vec3(p));
  auto d = gpu.evaluate(f);
  return {d.begin(), d.end()};
}

inline std::vector<double> float_distances(const Module& m, const std::vector<glm::dvec3>& points) {
  Evaluator<float> e(m);
  std::vector<double> out;
  for (const auto& p : points) out.push_back(static_cast<double>(e.distance_at(p)));
  return out;
}

}  // namespace sdfc::test
