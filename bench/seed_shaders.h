#pragma once
// The baselines for the frame-time curves: the seed report's two scenes written by hand in its style
// (a loop over a ball-position uniform array; a loop over a fractalIteration uniform). They draw the
// same scenes as examples/bouncy_balls.json and examples/fractal.json with the same camera, march
// rule, march constants, evaluations per normal and shading, so a frame-time ratio measures how the
// scene's distance code is written and nothing else. The benchmark checks that each baseline's image
// matches the generated shader's before it reports a ratio.
#include <string>
#include <vector>

#include "glsl/emit.h"
#include "scene/render_settings.h"

namespace sdfc::bench {

struct BaselineShader {
  std::string fragment;               // a complete glsl410 fragment shader
  std::vector<UniformInfo> uniforms;  // with defaults, for gl::ImageRenderer
};

// Balls: uniforms ballPos[max_balls], ballCount, visibleSize, blending (set them per frame).
// `step_factor` is march_step_factor(render.march, the scene's Lipschitz bound): the generated
// shader's step, so both march alike.
BaselineShader seed_balls_shader(const RenderSettings& render, int max_balls, double step_factor = 1.0);
// Fractal: uniform int fractalIteration (set it per frame).
BaselineShader seed_fractal_shader(const RenderSettings& render, double step_factor = 1.0);

}  // namespace sdfc::bench
