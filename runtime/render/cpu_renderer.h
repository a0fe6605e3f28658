#pragma once
// The CPU twin of the full shader (compiler/glsl/full_shader.cpp): the same camera, march, normals,
// shading and effects, evaluated with the interpreter (Evaluator<float>, or Evaluator<double> for a
// double-precision reference). `sdfc render --cpu` draws with it, and the tests hold the two images
// against each other.
#include <string>
#include <vector>

#include "glsl/emit.h"
#include "ir/ir.h"
#include "scene/render_settings.h"

namespace sdfc::render {

struct CpuRenderStats {
  double mean_steps = 0;     // march steps per pixel
  double evaluations = 0;    // sceneSDF evaluations in all (march, normals, shadows, occlusion)
  double shadow_evaluations = 0;  // of which on shadow rays
};

// The scalar the whole render runs in: camera, ray directions, march, normals, shadows, occlusion and
// shading. Float is the shader's twin (bit for bit what the float renderer always drew); double is
// the same algorithm with the same constants in double, a reference for how much float costs.
enum class Precision { Float, Double };

// What one pixel's primary ray found.
struct PixelGeometry {
  double t = -1;                 // distance along the ray to the hit; -1 for a miss
  double normal[3] = {0, 0, 0};  // the estimated unit normal at the hit (zero for a miss)
  int steps = 0;                 // march steps this ray took
  int evaluations = 0;           // sceneSDF evaluations for this pixel: march + normals + shadow rays + occlusion
  // The lit shading's shadow rays, as the full shader's Geometry mode writes them (its second target):
  // one per light the surface faces, from the hit nudged along the normal.
  int shadow_steps = 0;   // evaluations on this pixel's shadow rays, all lights together
  int shadow_rays = 0;    // shadow rays traced
  double shadow = 0;      // the sum of their results: 1 lit, 0 blocked, between for soft shadows
};

struct CpuRenderOptions {
  Precision precision = Precision::Float;
  unsigned threads = 0;  // 0: all hardware threads
  // `param_overrides[i]`, when non-empty, replaces param i's value (e.g. ball centres from physics).
  std::vector<std::vector<double>> param_overrides;
  // When set: resized to width*height, rows top to bottom like the image, and filled in every
  // RenderMode. HitMask and Heatmap compute no normals: normal stays zero and evaluations == steps;
  // the shadow fields are filled where the lit shading traces shadow rays (Shaded and Geometry).
  // The pixels' evaluations sum to CpuRenderStats::evaluations and their mean steps is mean_steps.
  std::vector<PixelGeometry>* geometry = nullptr;
};

// RGBA8, rows top to bottom, exactly as ImageRenderer returns them. Rays march in lockstep batches
// (a wavefront), so each step is one batched walk over the IR; rows are split over the threads.
std::vector<unsigned char> render_cpu(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
                                      const CpuRenderOptions& options, CpuRenderStats* stats = nullptr);

// The same in float, without geometry: the form the CLI and the GL comparisons call.
std::vector<unsigned char> render_cpu(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
                                      CpuRenderStats* stats = nullptr, unsigned threads = 0,
                                      const std::vector<std::vector<double>>& param_overrides = {});

// Writes RGBA8 rows as a PNG; false when the file cannot be written.
bool write_png(const std::string& path, const std::vector<unsigned char>& rgba, int width, int height);

}  // namespace sdfc::render
