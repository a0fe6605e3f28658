// The CPU renderer on its own (no GL): per-pixel geometry (hit distance, normal, steps, evaluations),
// double precision against float, and the options overload against the original one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/cpu_renderer.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using render::CpuRenderOptions;
using render::CpuRenderStats;
using render::PixelGeometry;
using render::Precision;

namespace {

struct Compiled {
  Scene scene;
  Module module;
};

Compiled compile(const std::string& json) {
  Compiled c{scene_from(json), {}};
  c.module = compile_scene(c.scene, CompileOptions{}, "test.json").module;
  return c;
}

// The primary ray of pixel (x, y), rows top to bottom, computed in double independently of the
// renderer from the shader's camera: gl_FragCoord pixel centres, y from the bottom.
struct RayD {
  glm::dvec3 ro, rd;
};
RayD primary_ray(const RenderSettings& r, int x, int y, int w, int h) {
  glm::dvec3 position(r.camera_position[0], r.camera_position[1], r.camera_position[2]);
  glm::dvec3 target(r.camera_target[0], r.camera_target[1], r.camera_target[2]);
  glm::dvec3 forward = glm::normalize(target - position);
  glm::dvec3 side = glm::cross(forward, glm::dvec3(0, 1, 0));
  glm::dvec3 right = glm::length(side) > 0 ? glm::normalize(side) : glm::dvec3(1, 0, 0);
  glm::dvec3 up = glm::cross(right, forward);
  double focal = 1.0 / std::tan(r.fov * std::numbers::pi / 180.0 * 0.5);
  double ux = (2.0 * (x + 0.5) - w) / h, uy = (2.0 * (h - 1 - y + 0.5) - h) / h;
  return {position, glm::normalize(right * ux + up * uy + forward * focal)};
}

double epsilon_at(const MarchSettings& m, double t) {
  return m.epsilon_mode == EpsilonMode::Relative ? m.epsilon * std::max(t, 1.0) : m.epsilon;
}

const char* name(Precision p) { return p == Precision::Float ? "float" : "double"; }

const std::string kSpherePlane = R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
    {"op": "plane", "offset": -1}]}, "render": {"camera": {"position": [0, 2, 5], "target": [0, 0, 0]}}})";

}  // namespace

TEST_CASE("hits lie on the surface and their normals are the surface's") {
  Compiled c = compile(kSpherePlane);
  const RenderSettings& r = c.scene.render_settings;
  const Evaluator<double> exact(c.module);
  const int w = 160, h = 120;
  for (Precision precision : {Precision::Float, Precision::Double}) {
    INFO(name(precision));
    const bool is_float = precision == Precision::Float;
    std::vector<PixelGeometry> geo;
    CpuRenderOptions o;
    o.precision = precision;
    o.geometry = &geo;
    render::render_cpu(c.module, r, RenderMode::Shaded, w, h, o);
    REQUIRE(geo.size() == static_cast<std::size_t>(w * h));
    // The march stops where the distance falls below epsilon(t) (relative by default: epsilon *
    // max(t, 1)); the field is exact (no overshoot), so |sdf| at the hit is below that. The hit point
    // is recomputed here in double from the double camera: a float render's own ray direction and
    // point differ from it by a few float ulps of t, so float gets a slack of 8 ulps of max(t, 1)
    // (2^-20 relative); double's differ by double rounding only (1e-12 of max(t, 1)).
    const double slack = is_float ? std::ldexp(1.0, -20) : 1e-12;
    // Unit normals: normalize() leaves |n| within a few ulps of 1, 1e-5 in float (the brief's
    // tolerance), 1e-12 in double.
    const double unit_tol = is_float ? 1e-5 : 1e-12;
    // Tetrahedral differences with step h on a unit sphere are off by O(h / R) = 5e-4 rad (0.03
    // degrees); float adds its rounding of the distances (~1e-7) over the differences (~h): ~3e-4
    // rad more. 0.1 degrees (1.7e-3 rad) holds both with room and still catches a normal taken from
    // the wrong pixel or point, which is off by far more.
    const double angle_tol = 0.1 * std::numbers::pi / 180.0;
    std::size_t sphere_hits = 0, plane_hits = 0, misses = 0;
    double worst_excess = -1, worst_angle = 0, worst_unit = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const PixelGeometry& g = geo[static_cast<std::size_t>(y * w + x)];
        glm::dvec3 n(g.normal[0], g.normal[1], g.normal[2]);
        if (g.t < 0) {
          ++misses;
          CHECK(g.t == -1);
          CHECK(n == glm::dvec3(0));
          continue;
        }
        RayD ray = primary_ray(r, x, y, w, h);
        glm::dvec3 p = ray.ro + ray.rd * g.t;
        double d = exact.distance_at(p);
        double excess = std::fabs(d) - (epsilon_at(r.march, g.t) + slack * std::max(g.t, 1.0));
        worst_excess = std::max(worst_excess, excess);
        if (excess >= 0) {
          INFO("pixel " << x << "," << y << " t " << g.t << " sdf " << d);
          CHECK(excess < 0);
        }
        double unit = std::fabs(glm::length(n) - 1.0);
        worst_unit = std::max(worst_unit, unit);
        if (unit > unit_tol) CHECK(unit <= unit_tol);
        double sphere = glm::length(p) - 1.0, plane = p.y + 1.0;
        // Near the union's crease there is no single analytic normal. The tetrahedron's samples are
        // sqrt(3) h from p and both distances are 1-Lipschitz, so where they differ by more than
        // 2 sqrt(3) h (< 4h) every sample takes the same surface; closer than that is skipped.
        if (std::fabs(sphere - plane) < 4 * r.march.normal_step) continue;
        glm::dvec3 analytic = std::fabs(sphere) < std::fabs(plane) ? glm::normalize(p) : glm::dvec3(0, 1, 0);
        (std::fabs(sphere) < std::fabs(plane) ? sphere_hits : plane_hits)++;
        double angle = std::acos(std::clamp(glm::dot(n, analytic) / glm::length(n), -1.0, 1.0));
        worst_angle = std::max(worst_angle, angle);
        if (angle > angle_tol) {
          INFO("pixel " << x << "," << y << " normal " << n.x << " " << n.y << " " << n.z);
          CHECK(angle <= angle_tol);
        }
      }
    INFO("worst |sdf| excess over the rule " << worst_excess << ", worst angle " << worst_angle << " rad, worst | |n| - 1 | "
                                             << worst_unit);
    CHECK(sphere_hits > 1000);  // both surfaces are seen, and the sky
    CHECK(plane_hits > 1000);
    CHECK(misses > 100);
  }
}

TEST_CASE("double precision marches closer to the exact hit than float") {
  // A unit sphere at the origin, head on from z = 5, with an absolute epsilon of 1e-7: below float's
  // resolution near t = 4 (half an ulp of 4 is 2.4e-7), so a float ray either lands within an ulp or
  // two by luck or stalls (t + d == t) until max_steps and misses; double resolves it easily.
  Compiled c = compile(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"camera": {"position": [0, 0, 5],
      "target": [0, 0, 0], "fov": 30}, "march": {"epsilon": 1e-7, "epsilon_mode": "absolute"}}})");
  const RenderSettings& r = c.scene.render_settings;
  const double epsilon = r.march.epsilon;
  const int w = 64, h = 48;
  std::vector<PixelGeometry> geo[2];  // float, double
  for (Precision precision : {Precision::Float, Precision::Double}) {
    CpuRenderOptions o;
    o.precision = precision;
    o.geometry = &geo[precision == Precision::Float ? 0 : 1];
    render::render_cpu(c.module, r, RenderMode::HitMask, w, h, o);
  }
  // |t - t_exact| per pixel whose exact ray hits (t_exact: the ray-sphere intersection in double);
  // a miss counts as infinitely far off. `both`: the pixels both precisions hit.
  std::vector<double> all[2], both[2];
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      RayD ray = primary_ray(r, x, y, w, h);
      double b = glm::dot(ray.ro, ray.rd), disc = b * b - (glm::dot(ray.ro, ray.ro) - 1.0);
      if (disc < 0.05) continue;  // misses, and grazing rays (cos of incidence below 0.22)
      double t_exact = -b - std::sqrt(disc);
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      for (int k = 0; k < 2; ++k) all[k].push_back(geo[k][i].t < 0 ? INFINITY : std::fabs(geo[k][i].t - t_exact));
      if (geo[0][i].t >= 0 && geo[1][i].t >= 0)
        for (int k = 0; k < 2; ++k) both[k].push_back(all[k].back());
      // Double stops with 0 <= sdf < epsilon, short of the surface by sdf / cos(incidence) (sqrt(disc)
      // is the cosine on a unit sphere) and never past it: 1e-12 allows for double rounding.
      INFO("pixel " << x << "," << y << " t " << geo[1][i].t << " exact " << t_exact);
      REQUIRE(geo[1][i].t >= 0);
      CHECK(t_exact - geo[1][i].t > -1e-12);
      CHECK(t_exact - geo[1][i].t < epsilon / std::sqrt(disc) + 1e-12);
    }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  REQUIRE(all[0].size() > 500);
  INFO("median error: float " << median(all[0]) << ", double " << median(all[1]) << "; over the " << both[0].size()
                              << " pixels both hit: float " << median(both[0]) << ", double " << median(both[1]));
  CHECK(median(all[1]) < median(all[0]));
  // And not only because float misses: where float does hit, it is still further off.
  REQUIRE(both[0].size() > 50);
  CHECK(median(both[1]) < median(both[0]));
}

TEST_CASE("double and float renders of the examples agree") {
  const int w = 160, h = 120;
  for (const char* example : {"fractal", "primitives"}) {
    INFO(example);
    Compiled c = compile(read_text(source_dir() + "/examples/" + example + ".json"));
    auto render = [&](RenderMode mode, Precision precision) {
      CpuRenderOptions o;
      o.precision = precision;
      return render::render_cpu(c.module, c.scene.render_settings, mode, w, h, o);
    };
    // The tolerances render_test holds the GL shader and the CPU twin to, for the same reasons:
    // silhouettes may differ where a grazing ray's last steps straddle epsilon (here float's
    // rounding against double's), on at most 1% of pixels; a channel more than 8 levels off on at
    // most 2% of pixels (those silhouettes and shadow edges), the mean under one level.
    auto mask_f = render(RenderMode::HitMask, Precision::Float), mask_d = render(RenderMode::HitMask, Precision::Double);
    std::size_t mask_diff = 0, hits = 0;
    for (std::size_t i = 0; i < mask_f.size(); i += 4) {
      mask_diff += mask_f[i] != mask_d[i];
      hits += mask_d[i] == 255;
    }
    CHECK(hits > 100);  // the camera sees the scene
    CHECK(mask_diff < static_cast<std::size_t>(w * h / 100));
    auto color_f = render(RenderMode::Shaded, Precision::Float), color_d = render(RenderMode::Shaded, Precision::Double);
    std::size_t far_off = 0;
    double total = 0;
    for (std::size_t i = 0; i < color_f.size(); i += 4) {
      int worst = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        int d = std::abs(int(color_f[i + k]) - int(color_d[i + k]));
        worst = std::max(worst, d);
        total += d;
      }
      far_off += worst > 8;
    }
    INFO("mask pixels differing " << mask_diff << ", colour pixels more than 8 levels off " << far_off << ", mean "
                                  << total / (w * h * 3));
    CHECK(far_off < static_cast<std::size_t>(w * h / 50));
    CHECK(total / (w * h * 3) < 1.0);
    CHECK(color_f != color_d);  // the double path really is a different computation
  }
}

TEST_CASE("per-pixel evaluations and steps add up to the render's statistics") {
  const int w = 96, h = 72;
  // Every effect that evaluates the field (normals, soft or hard shadows from two lights, occlusion),
  // every normal method, in every mode and both precisions. Sums of integers in double are exact
  // here (far below 2^53), so the comparisons are exact.
  for (const char* normals : {"forward", "central", "tetrahedral"})
    for (const char* shadows : {"none", "hard", "soft"}) {
      const bool occlusion = std::string(shadows) != "hard";
      Compiled c = compile(std::string(R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
          {"op": "translate", "offset": [1.6, -0.5, 0], "child": {"op": "box", "half_size": [0.5, 0.5, 0.5]}}, {"op": "plane", "offset": -1}]},
          "render": {"camera": {"position": [0, 2, 5], "target": [0, 0, 0]}, "shading": "lit", "lights": [{"direction": [0.6, 0.8, 0.4]},
          {"direction": [-0.5, 0.3, 0.2], "intensity": 0.5}], "shadows": ")") + shadows + R"(", "ambient_occlusion": )" +
                           (occlusion ? "true" : "false") + R"(, "march": {"normals": ")" + normals + R"("}}})");
      const int normal_evals = std::string(normals) == "central" ? 6 : 4;
      const std::vector<glm::dvec3> light_dirs = {glm::normalize(glm::dvec3(0.6, 0.8, 0.4)), glm::normalize(glm::dvec3(-0.5, 0.3, 0.2))};
      for (RenderMode mode : {RenderMode::Shaded, RenderMode::HitMask, RenderMode::Heatmap})
        for (Precision precision : {Precision::Float, Precision::Double}) {
          INFO(normals << " normals, " << shadows << " shadows, mode " << int(mode) << ", " << name(precision));
          std::vector<PixelGeometry> geo;
          CpuRenderOptions o;
          o.precision = precision;
          o.geometry = &geo;
          CpuRenderStats stats;
          render::render_cpu(c.module, c.scene.render_settings, mode, w, h, o, &stats);
          REQUIRE(geo.size() == static_cast<std::size_t>(w * h));
          long long steps = 0, evaluations = 0;
          std::size_t hits = 0, wrong = 0;
          for (const PixelGeometry& g : geo) {
            steps += g.steps;
            evaluations += g.evaluations;
            hits += g.t >= 0;
            // Per pixel: a miss (and every pixel of the hit mask and heat map, which compute no
            // normals) costs its march steps; a shaded hit adds the normal's samples, 5 occlusion
            // samples, and with shadows at least one step per shadow ray: one per light the surface
            // faces (no ray leaves a surface facing away from its light). A light within 1e-6 of
            // edge-on may go either way (the float normal), so it is counted for neither bound.
            int expected = g.steps;
            if (mode == RenderMode::Shaded && g.t >= 0) expected += normal_evals + (occlusion ? 5 : 0);
            bool shadowed = mode == RenderMode::Shaded && g.t >= 0 && std::string(shadows) != "none";
            int facing = 0, edge_on = 0;
            for (const glm::dvec3& l : light_dirs) {
              double cosine = g.normal[0] * l.x + g.normal[1] * l.y + g.normal[2] * l.z;
              facing += cosine > 1e-6;
              edge_on += std::fabs(cosine) <= 1e-6;
            }
            // A ray that misses the scene's box takes no step (rays are clipped to it); a hit took one.
            wrong += (g.t >= 0 && g.steps < 1) ||
                     (shadowed ? g.evaluations < expected + facing || (facing + edge_on == 0 && g.evaluations != expected)
                               : g.evaluations != expected);
            if (mode != RenderMode::Shaded) wrong += g.normal[0] != 0 || g.normal[1] != 0 || g.normal[2] != 0;
          }
          CHECK(wrong == 0);
          CHECK(hits > 1000);
          CHECK(static_cast<double>(evaluations) == stats.evaluations);
          CHECK(static_cast<double>(steps) / (double(w) * h) == stats.mean_steps);
        }
    }
}

TEST_CASE("float through the options overload is the original render byte for byte") {
  // Same scenes, modes and overrides through both entry points: images and statistics identical, and
  // asking for geometry or a thread count changes neither.
  const int w = 96, h = 72;
  std::vector<std::string> scenes;
  for (const auto& path : example_paths()) scenes.push_back(read_text(path));
  scenes.push_back(R"({"version": 1, "params": {"size": {"type": "float", "default": 1, "min": 0.1, "max": 3}},
      "root": {"op": "sphere", "radius": {"param": "size"}}, "render": {"camera": {"position": [0, 2, 5], "target": [0, 0, 0]},
      "shading": "lit", "shadows": "soft", "ambient_occlusion": true, "fog": {"density": 0.05}}})");
  for (const auto& text : scenes) {
    Compiled c = compile(text);
    INFO(text.substr(0, 160));
    std::vector<std::vector<double>> overrides;
    if (!c.scene.params.empty() && c.scene.params[0].name == "size") overrides = {{1.5}};
    for (RenderMode mode : {RenderMode::Shaded, RenderMode::HitMask, RenderMode::Heatmap}) {
      INFO("mode " << int(mode));
      CpuRenderStats old_stats, new_stats, threaded_stats;
      auto old_image = render::render_cpu(c.module, c.scene.render_settings, mode, w, h, &old_stats, 0, overrides);
      std::vector<PixelGeometry> geo, geo_threaded;
      CpuRenderOptions o;
      o.param_overrides = overrides;
      o.geometry = &geo;
      auto new_image = render::render_cpu(c.module, c.scene.render_settings, mode, w, h, o, &new_stats);
      CHECK(new_image == old_image);
      CHECK(new_stats.mean_steps == old_stats.mean_steps);
      CHECK(new_stats.evaluations == old_stats.evaluations);
      o.threads = 3;
      o.geometry = &geo_threaded;
      CHECK(render::render_cpu(c.module, c.scene.render_settings, mode, w, h, o, &threaded_stats) == old_image);
      CHECK(threaded_stats.evaluations == old_stats.evaluations);
      bool same_geometry = true;
      for (std::size_t i = 0; i < geo.size(); ++i)
        same_geometry &= geo[i].t == geo_threaded[i].t && geo[i].steps == geo_threaded[i].steps &&
                         geo[i].evaluations == geo_threaded[i].evaluations && geo[i].normal[0] == geo_threaded[i].normal[0] &&
                         geo[i].normal[1] == geo_threaded[i].normal[1] && geo[i].normal[2] == geo_threaded[i].normal[2];
      CHECK(same_geometry);
      if (!overrides.empty()) {  // the override reaches the render: the default-sized sphere draws differently
        auto plain = render::render_cpu(c.module, c.scene.render_settings, mode, w, h);
        CHECK(plain != old_image);
      }
    }
  }
}
