// The full shader's march held to its CPU twin ray by ray (issue 28). The image comparisons
// (render_test.cpp) allow 2% of pixels off and `check` and `fuzz` compare distances point by point
// without marching, so a relaxed step-back from the wrong point, relaxed hard shadows that ignore
// shadow_epsilon and a shadow origin moved tenfold in the twin all passed them. Here the full
// shader's Geometry mode writes, per pixel, the primary ray's steps and final t and its shadow rays'
// steps, count and results (glsl/emit.h, RenderMode::Geometry), the CPU twin fills PixelGeometry
// with the same, and the two must agree: counts exactly, t and soft shadows within the tolerances
// below (spec/tolerance.md, "The march, ray by ray").
#include <catch2/catch.hpp>

#include <cmath>

#include "check/random_scene.h"
#include "passes/pass.h"
#include "render/cpu_renderer.h"
#include "support/gl_fixture.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

// Small, for CI's two slow cores: 1,728 rays per render.
constexpr int kWidth = 48, kHeight = 36;
constexpr std::size_t kRays = static_cast<std::size_t>(kWidth * kHeight);
const double kUlp = std::ldexp(1.0, -23);  // one float ulp of 1

// What one pixel's rays did, on either side.
struct RayRecord {
  double t = -1;  // the primary ray's hit distance, -1 for a miss
  int steps = 0;
  int shadow_steps = 0, shadow_rays = 0;
  double shadow = 0;  // the sum of the shadow rays' results
  int evaluations = 0;  // the twin's sceneSDF calls for the pixel (its occlusion's included)
};

std::vector<RayRecord> gl_rays(const CompileOutput& out) {
  gl::ImageRenderer gpu(gl_context(), out.glsl, out.uniforms);
  std::vector<std::vector<float>> targets = gpu.render_float_targets(kWidth, kHeight, 2);
  REQUIRE(targets.size() == 2);
  std::vector<RayRecord> rays(kRays);
  for (std::size_t i = 0; i < kRays; ++i) {
    const float* g = &targets[0][i * 4];
    const float* s = &targets[1][i * 4];
    CHECK(s[3] == 0.0f);  // the shadow target's unused channel: a misplaced write would show here
    rays[i] = {g[2], static_cast<int>(g[3]), static_cast<int>(s[0]), static_cast<int>(s[1]), s[2], 0};
  }
  return rays;
}

std::vector<RayRecord> cpu_rays(const CompileOutput& out, const RenderSettings& r) {
  std::vector<render::PixelGeometry> geo;
  render::CpuRenderOptions o;
  o.geometry = &geo;
  render::render_cpu(out.module, r, RenderMode::Geometry, kWidth, kHeight, o);
  std::vector<RayRecord> rays;
  for (const auto& g : geo) rays.push_back({g.t, g.steps, g.shadow_steps, g.shadow_rays, g.shadow, g.evaluations});
  return rays;
}

// Shadow rays stop below shadow_epsilon: 0.0031 is apart from the march's epsilon (5e-4, relative:
// 5e-4 max(t, 1)) at every t the examples' rays take to matter, so a shadow ray blocked at the wrong
// epsilon ends at another step. 0 is the default (the march's epsilon, absolute).
enum class Variant { None, HardOwnEpsilon, HardDefault, Soft };
constexpr Variant kVariants[] = {Variant::None, Variant::HardOwnEpsilon, Variant::HardDefault, Variant::Soft};
const char* variant_name(Variant v) {
  return v == Variant::None ? "no shadows" : v == Variant::HardOwnEpsilon ? "hard shadows, shadow_epsilon 0.0031"
                                         : v == Variant::HardDefault    ? "hard shadows, default shadow_epsilon"
                                                                        : "soft shadows";
}

// What one scene's comparisons covered, summed over its renders.
struct Covered {
  std::size_t rays = 0, hits = 0, shadow_rays = 0, shadow_steps = 0, blocked = 0;
  std::size_t cut = 0;  // not compared: llvmpipe's loop limit may have cut them short
  std::size_t differ = 0;  // compared, and their counts differ (at most kMostDiffer per render)
};

// llvmpipe ends all loops of a shader invocation after 65,535 passes in all (spec/tolerance.md,
// "Renderer limits"), and one invocation runs a block of pixels in lanes that share the count; past
// it a ray is not the twin's. A pixel is compared only where every pixel of its 8 x 8 block (GL's
// rows, bottom-up; llvmpipe's blocks are 4 x 4, within these) stays below the limit at the bound:
// each sceneSDF call at most loop_iterations passes, plus its march or shadow loop's own pass.
std::vector<bool> within_loop_limit(const std::vector<RayRecord>& cpu, double loop_iterations) {
  const int bw = (kWidth + 7) / 8, bh = (kHeight + 7) / 8;
  std::vector<int> most(static_cast<std::size_t>(bw * bh), 0);
  auto block = [&](std::size_t i) {
    const int x = static_cast<int>(i) % kWidth, gl_y = kHeight - 1 - static_cast<int>(i) / kWidth;
    return static_cast<std::size_t>((gl_y / 8) * bw + x / 8);
  };
  for (std::size_t i = 0; i < kRays; ++i) most[block(i)] = std::max(most[block(i)], cpu[i].evaluations);
  std::vector<bool> ok(kRays);
  for (std::size_t i = 0; i < kRays; ++i) ok[i] = most[block(i)] * (loop_iterations + 1) < kLlvmpipeLoopLimit;
  return ok;
}

// Rays whose counts may differ in one render of 1,728 (0.5%). Both sides do the same float
// operations in the same order, but llvmpipe's sqrt (length(), so every sdfc_length) is not
// correctly rounded: a unit sphere's distance differs from the twin's by an ulp at 501 of 4,000
// random points (12.5%), and the fov-60 camera's tan differs too (repetition.json). A ray whose
// decision (d below epsilon, a relaxed step going back, t past its end) falls within that ulp takes
// a step more or less. Measured: at most 3 such rays in a render (random graphs 2 and 9;
// repetition.json, relaxed with hard shadows: 2), 38 in all of the 168 renders below (0.013% of
// their rays); every other ray agrees exactly.
constexpr std::size_t kMostDiffer = kRays / 200;

// One render of `base` with the march method and shadows given, on both sides, compared ray by ray.
Covered compare_rays(const Scene& base, MarchMethod method, Variant variant) {
  Scene s = base;
  RenderSettings& r = s.render_settings;
  r.march.method = method;
  r.shadows = variant == Variant::None ? Shadows::None : variant == Variant::Soft ? Shadows::Soft : Shadows::Hard;
  r.march.shadow_epsilon = variant == Variant::HardOwnEpsilon ? 0.0031 : 0.0;
  if (r.shadows != Shadows::None && r.shading != Shading::Lit) {
    r.shading = Shading::Lit;  // shadows are the lit shading's
    if (r.lights.empty()) r.lights.push_back(Light{});
  }
  CompileOptions o;
  o.full_shader = true;
  o.mode = RenderMode::Geometry;
  CompileOutput out = compile_scene(s, o, "march.json");
  const std::vector<RayRecord> gl = gl_rays(out), cpu = cpu_rays(out, r);
  REQUIRE(gl.size() == kRays);
  REQUIRE(cpu.size() == kRays);
  const std::vector<bool> compared = within_loop_limit(cpu, out.loop_iterations);
  const double camera = std::max({std::fabs(r.camera_position[0]), std::fabs(r.camera_position[1]), std::fabs(r.camera_position[2])});
  Covered c;
  std::size_t wrong = 0;  // rays whose counts agree but whose t or shadow results do not
  for (std::size_t i = 0; i < kRays; ++i) {
    const RayRecord &a = gl[i], &b = cpu[i];
    if (!compared[i]) {
      ++c.cut;
      continue;
    }
    ++c.rays;
    c.hits += b.t >= 0;
    c.shadow_rays += static_cast<std::size_t>(b.shadow_rays);
    c.shadow_steps += static_cast<std::size_t>(b.shadow_steps);
    if (r.shadows == Shadows::Hard) c.blocked += static_cast<std::size_t>(b.shadow_rays - std::lround(b.shadow));
    // Step counts, hits and shadow-ray counts: exactly, but for kMostDiffer rays (above).
    if (a.steps != b.steps || (a.t >= 0) != (b.t >= 0) || a.shadow_rays != b.shadow_rays || a.shadow_steps != b.shadow_steps) {
      if (c.differ++ == 0)
        UNSCOPED_INFO("first ray whose counts differ: pixel " << i % kWidth << "," << i / kWidth << ": GL steps " << a.steps
                      << " t " << a.t << " shadow steps " << a.shadow_steps << " rays " << a.shadow_rays << "; CPU steps "
                      << b.steps << " t " << b.t << " shadow steps " << b.shadow_steps << " rays " << b.shadow_rays);
      continue;
    }
    bool same = true;
    // t: the sum of `steps` distances, each of which GL and the twin compute within a few ulps of
    // the point it is taken at (|p| <= |camera| + t): 16 ulps per step of that magnitude (measured
    // worst: 0.043 of it, repetition.json, whose cells round at far points).
    if (a.t >= 0 && b.t >= 0) same = same && std::fabs(a.t - b.t) <= b.steps * 16 * kUlp * (1 + camera + b.t);
    else same = same && a.t == -1 && b.t == -1;
    // Shadow results: hard ones are 0 or 1 per ray, so their sum is exact. Soft ones are the least
    // k h / t along the ray, from t = 0.01 on: an error e in h (the shadow ray starts at the hit
    // nudged 0.002 along a normal whose finite differences, 5e-4 apart, carry the distances' ulps:
    // about 1e-6 at |p| ~ 10) moves a result by up to k e / 0.01, k up to 12 (fractal.json): 1/256
    // per ray (one 8-bit level of the image; measured worst: 2.8e-3, a random graph's bend).
    if (r.shadows == Shadows::Soft) same = same && std::fabs(a.shadow - b.shadow) <= b.shadow_rays / 256.0;
    else same = same && a.shadow == b.shadow;
    if (!same && wrong++ == 0)
      UNSCOPED_INFO("first ray whose t or shadow results differ: pixel " << i % kWidth << "," << i / kWidth << ": GL t " << a.t
                    << " shadow " << a.shadow << "; CPU t " << b.t << " shadow " << b.shadow << " (steps " << b.steps << ")");
  }
  INFO(c.differ << " rays' counts and " << wrong << " rays' t or shadows differ of " << c.rays << " compared");
  CHECK(wrong == 0);
  CHECK(c.differ <= kMostDiffer);
  CHECK(c.rays + c.cut == kRays);
  CHECK(c.rays >= kRays / 2);  // a comparison that compared few rays held little
  // Shadow rays where the variant has them (each at least one step), none where it has not.
  if (r.shadows == Shadows::None) CHECK(c.shadow_steps == 0);
  else CHECK(c.shadow_steps >= c.shadow_rays);
  return c;
}

// Every method and shadow variant of one scene; what they covered, summed.
Covered compare_all(const Scene& s) {
  Covered all;
  for (MarchMethod method : {MarchMethod::Sphere, MarchMethod::Relaxed})
    for (Variant v : kVariants) {
      INFO((method == MarchMethod::Sphere ? "sphere" : "relaxed") << " march, " << variant_name(v));
      Covered c = compare_rays(s, method, v);
      all.rays += c.rays, all.hits += c.hits, all.shadow_rays += c.shadow_rays, all.shadow_steps += c.shadow_steps;
      all.blocked += c.blocked, all.cut += c.cut, all.differ += c.differ;
    }
  return all;
}

// A random graph framed by the camera: the generator's scenes have no render block, and the
// default camera, 12 units off, sees most of them as a few pixels. Two lights, so that a pixel's
// shadow rays add up.
Scene framed_random_scene(std::uint64_t seed) {
  RandomSceneOptions o;
  o.far_probability = 0;  // a graph placed 1e4 out is a speck in a frame of its box
  Scene s = scene_from(random_scene(seed, o).dump());
  const Bounds b = scene_bounds(compile_scene(s, CompileOptions{}, "random.json").module);
  std::array<double, 3> centre{0, 0, 0};
  double radius = 2;
  bool finite = !b.empty;
  for (int a = 0; a < 3; ++a) finite = finite && std::isfinite(b.lo[a]) && std::isfinite(b.hi[a]);
  if (finite) {
    radius = 0;
    for (int a = 0; a < 3; ++a) centre[a] = (b.lo[a] + b.hi[a]) / 2, radius = std::max(radius, (b.hi[a] - b.lo[a]) / 2);
    radius = std::clamp(radius, 0.5, 20.0);
  }
  RenderSettings& r = s.render_settings;
  r.camera_target = centre;
  // 2.6 box radii off (the 45 degree view spans 2.4 at that distance), from above and to the side.
  r.camera_position = {centre[0] + 1.3 * radius, centre[1] + 1.1 * radius, centre[2] + 2.0 * radius};
  r.lights = {Light{}, Light{{-0.5, 0.7, -0.3}, {1, 1, 1}, 0.6}};
  return s;
}

}  // namespace

TEST_CASE("every example marches ray by ray as the CPU twin does with each method and shadow kind") {
  for (const auto& path : example_paths()) {
    INFO(path);
    Covered c = compare_all(scene_from(read_text(path)));
    // 8 renders of 1,728 rays each; the camera sees each scene, and its shadow rays are traced and
    // some blocked (with hard shadows, in 4 of the 8). Only city.json's culled union tables (a bound
    // of 880 passes per call) leave rays uncompared.
    CHECK(c.rays + c.cut == 8 * kRays);
    CHECK(c.rays >= 8 * kRays * 3 / 4);
    CHECK(c.hits >= 8 * 300);
    CHECK(c.shadow_rays >= 6 * 100);
    CHECK(c.blocked > 0);
  }
}

TEST_CASE("random graphs march ray by ray as the CPU twin does with each method and shadow kind") {
  Covered all;
  std::size_t seen = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    INFO("random graph " << seed);
    Covered c = compare_all(framed_random_scene(seed));
    CHECK(c.rays + c.cut == 8 * kRays);
    seen += c.hits > 0;
    all.hits += c.hits, all.shadow_rays += c.shadow_rays, all.blocked += c.blocked;
  }
  // The framing works: most graphs are seen, with shadow rays and blocked ones among them.
  CHECK(seen >= 9);
  CHECK(all.hits >= 12 * 8 * kRays / 10);
  CHECK(all.shadow_rays >= all.hits / 4);
  CHECK(all.blocked > 0);
}
