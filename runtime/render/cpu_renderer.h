#pragma once
// The CPU twin of the full shader (compiler/glsl/full_shader.cpp): the same camera, march, normals,
// shading and effects, evaluated with the float interpreter. `sdfc render --cpu` draws with it, and
// the tests hold the two images against each other.
#include <vector>

#include "glsl/emit.h"
#include "ir/ir.h"
#include "scene/render_settings.h"

namespace sdfc::render {

struct CpuRenderStats {
  double mean_steps = 0;     // march steps per pixel
  double evaluations = 0;    // sceneSDF evaluations in all (march, normals, shadows, occlusion)
};

// RGBA8, rows top to bottom, exactly as ImageRenderer returns them. Rays march in lockstep batches
// (a wavefront), so each step is one batched walk over the IR; rows are split over `threads`.
// `param_overrides[i]`, when non-empty, replaces param i's value (e.g. ball centres from physics).
std::vector<unsigned char> render_cpu(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
                                      CpuRenderStats* stats = nullptr, unsigned threads = 0,
                                      const std::vector<std::vector<double>>& param_overrides = {});

// Writes RGBA8 rows as a PNG; false when the file cannot be written.
bool write_png(const std::string& path, const std::vector<unsigned char>& rgba, int width, int height);

}  // namespace sdfc::render
