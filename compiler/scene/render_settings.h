#pragma once
// The scene's "render" block: camera, shading, lights and effects, and the march settings. The full
// shader (and the CPU renderer) contain code only for what is enabled here.
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/diagnostics.h"

namespace sdfc {

enum class Shading { Normals, Lit };  // normal colours as in the seed report's balls, or lit
enum class Shadows { None, Hard, Soft };
enum class NormalMethod { Forward, Central, Tetrahedral };
enum class EpsilonMode { Absolute, Relative };  // relative: epsilon * max(t, 1)
// Sphere tracing steps the safe distance; relaxed steps `relaxation` times it and falls back to the
// safe step where that could have skipped a surface (Keinert et al., "Enhanced Sphere Tracing", 2014).
enum class MarchMethod { Sphere, Relaxed };

using Rgb = std::array<double, 3>;
using Xyz = std::array<double, 3>;

struct Light {
  Xyz direction{0.6, 0.8, 0.4};  // towards the light; normalized by the compiler
  Rgb color{1, 1, 1};
  double intensity = 1.0;
};

struct MarchSettings {
  int max_steps = 256;
  double epsilon = 0.0005;
  EpsilonMode epsilon_mode = EpsilonMode::Relative;
  double max_distance = 200.0;
  NormalMethod normals = NormalMethod::Tetrahedral;
  double normal_step = 0.0005;
  // Multiplies the safe step d / L (L: the scene's Lipschitz bound). Below 1 is more careful; above 1
  // over-relaxes and may step through thin features. 1 is the exact sphere-tracing step.
  double step_scale = 1.0;
  // Sphere by default: relaxed saves 5% to 12% of the evaluations on four of the five examples at the
  // same error, but llvmpipe draws it 4% to 43% slower (its loop body is longer and every lane runs
  // it); bouncy_balls takes 7% more evaluations (docs/benchmarks.md, section 2).
  MarchMethod method = MarchMethod::Sphere;
  // Relaxed: each step is relaxation times the safe step while the unbounding spheres of successive
  // points overlap; from the first that do not, the march steps back and goes on with the safe step.
  double relaxation = 1.6;
  // Soft shadows: each shadow step is the distance clamped to [0.01, shadow_max_step]; the cap keeps
  // the penumbra's sampling fine where a shadow ray passes a surface. 4 rather than the 0.5 of
  // Quilez's formulation: on the fractal it cuts the shadow evaluations from 21.0 to 10.2 per pixel
  // at the reference's same colour error, on symmetry from 12.2 to 10.6; 2 gave 11.2 and 10.6, and
  // larger caps under 2% more (docs/benchmarks.md, section 2).
  double shadow_max_step = 4.0;
  // Steps per shadow ray (hard and soft).
  int shadow_steps = 128;
  // Hard shadows: a shadow ray is blocked where the distance is below it (absolute). 0, the default,
  // means the march's epsilon, as before the setting existed.
  double shadow_epsilon = 0.0;
  double hard_shadow_epsilon() const { return shadow_epsilon > 0.0 ? shadow_epsilon : epsilon; }
};

struct RenderSettings {
  Xyz camera_position{6, 5, 10};
  Xyz camera_target{0, 1, 0};
  double fov = 45;  // vertical, degrees
  Shading shading = Shading::Normals;
  std::vector<Light> lights;  // lit shading only; empty means one default light
  double ambient = 0.2;
  Shadows shadows = Shadows::None;
  double shadow_softness = 8.0;  // soft shadows: larger is sharper
  bool ambient_occlusion = false;
  bool fog = false;
  double fog_density = 0.02;
  Rgb fog_color{0.35, 0.42, 0.52};
  Rgb background_top{0.35, 0.42, 0.52};
  Rgb background_bottom{0.08, 0.09, 0.11};
  MarchSettings march;
  // Bounds culling (passes/culling.h) in the generated code and the evaluator, and rays clipped to
  // the scene's box. false: the code of a scene without culling, for comparison.
  bool cull = true;
};

// The factor the march multiplies each distance by: step_scale / L when the scene's Lipschitz
// bound L exceeds 1, else step_scale. The shader and the CPU renderer both use this.
inline double march_step_factor(const MarchSettings& m, double lipschitz) {
  return lipschitz > 1.0 ? m.step_scale / lipschitz : m.step_scale;
}

// Reads the render block (null: all defaults), reporting problems at /render/... pointers.
bool read_render_settings(const nlohmann::json& block, DiagnosticSink& sink, RenderSettings& out);

}  // namespace sdfc
