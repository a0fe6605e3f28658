#include "render/cpu_renderer.h"

#include <stb/stb_image_write.h>

#include <cstdio>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <thread>

#include "eval/eval.h"
#include "kinds/common.h"
#include "passes/pass.h"

namespace sdfc::render {

namespace {

// The shader's literals are written below as T(0.002) and so on: the decimal rounded once to T. For
// float that is exactly the float literal (0.002f) the float-only renderer used, so the float path is
// unchanged bit for bit; these checks hold that for every literal the renderer uses.
static_assert(float(0.002) == 0.002f && float(0.01) == 0.01f && float(0.03) == 0.03f && float(0.95) == 0.95f);
static_assert(float(0.001) == 0.001f && float(0.8) == 0.8f && float(0.4545) == 0.4545f && float(0.5) == 0.5f);

// Degrees to radians: GLSL's radians(), pi/180. Float keeps the float-rounded constant the shader
// twin always used. Double uses pi/180 rounded to double, not that float constant widened: the float
// constant is 7.7e-9 (relative) below pi/180, which would narrow the double field of view by that
// much and move every off-centre ray, an error far above double rounding that the double reference
// exists to be free of.
template <typename T> constexpr T kDegree = T(0.017453292519943295);
template <> constexpr float kDegree<float> = 0.0174532924f;

template <typename T> cpu::V3<T> normalize(cpu::V3<T> v) {
  T l = cpu::length(v);
  return v / l;
}
using cpu::cross;
template <typename T> T clamp01(T x) { return std::min(std::max(x, T(0)), T(1)); }
template <typename T> cpu::V3<T> to_v(const std::array<double, 3>& a) {
  return {static_cast<T>(a[0]), static_cast<T>(a[1]), static_cast<T>(a[2])};
}
template <typename T> cpu::V3<T> mix(cpu::V3<T> a, cpu::V3<T> b, T t) { return a * (T(1) - t) + b * t; }

// The shader's sdfc_relax_back and sdfc_relax_advance (glsl/full_shader.cpp), operation for
// operation: over-relaxed stepping with the fallback, for primary and hard shadow rays.
template <typename T>
struct RelaxedStep {
  T omega = 1, r_prev = 0, taken = 0;  // the relaxation, the previous point's safe radius, the step that reached t
  // Goes back to the previous point's safe step where the spheres do not overlap; true if it did.
  bool back(T r, T& t) {
    if (!(omega > T(1) && r + r_prev < taken)) return false;
    t = t - taken + r_prev;
    taken = r_prev;
    omega = T(1);
    return true;
  }
  // One relaxed step; false once past t_end (a relaxed step past it falls back to the safe one first).
  bool advance(T r, T& t, T t_end) {
    r_prev = r;
    taken = omega * r;
    t += taken;
    if (t <= t_end) return true;
    if (!(omega > T(1) && t - taken + r_prev <= t_end)) return false;
    t = t - taken + r_prev;
    taken = r_prev;
    omega = T(1);
    return true;
  }
};

template <typename T>
struct Ray {
  std::size_t pixel;  // within the band of rows being drawn
  cpu::V3<T> ro, rd;
  T t = 0;
  T t_end = 0;  // where the ray leaves the scene's box, or max_distance
  int steps = 0;
  bool hit = false;
  RelaxedStep<T> relax;  // MarchMethod::Relaxed
};

template <typename T>
class RowRenderer {
 public:
  using V = cpu::V3<T>;

  RowRenderer(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
              const std::vector<std::vector<double>>& overrides)
      : eval_(m, overrides, r.cull),
        colour_eval_(uses_colour(m) ? std::make_unique<Evaluator<Coloured<T>>>(m, overrides, false) : nullptr),
        r_(r), mode_(mode), width_(width), height_(height),
        step_scale_(static_cast<T>(march_step_factor(r.march, scene_lipschitz(m)))),
        occlusion_slope_(r.shading == Shading::Lit && r.ambient_occlusion && has_divide(m)),
        gradient_scale_(static_cast<T>(static_cast<float>(gradient_scale(r.march)))),
        clip_(ray_clip_sides(scene_bounds(m), r.cull, r)) {}

  // Rows [y0, y1) into out (their first pixel) and, when non-null, geometry (the same pixel).
  void render_rows(int y0, int y1, unsigned char* out, PixelGeometry* geometry, CpuRenderStats& stats) {
    V position = to_v<T>(r_.camera_position), target = to_v<T>(r_.camera_target);
    V forward = normalize(target - position);
    V side = cross(forward, V(0, 1, 0));
    V right = cpu::length(side) > T(0) ? normalize(side) : V(1, 0, 0);
    V up = cross(right, forward);
    T focal = T(1) / std::tan(static_cast<T>(r_.fov) * kDegree<T> * T(0.5));
    std::vector<Ray<T>> rays;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width_; ++x) {
        // gl_FragCoord: pixel centres, y from the bottom.
        T fx = static_cast<T>(x) + T(0.5), fy = static_cast<T>(height_ - 1 - y) + T(0.5);
        T ux = (T(2) * fx - static_cast<T>(width_)) / static_cast<T>(height_);
        T uy = (T(2) * fy - static_cast<T>(height_)) / static_cast<T>(height_);
        V rd = normalize(right * ux + up * uy + forward * focal);
        Ray<T> ray;  // the march's state at its defaults (no -Wmissing-field-initializers)
        ray.pixel = static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
        ray.ro = position;
        ray.rd = rd;
        rays.push_back(ray);
      }
    march(rays, stats);
    for (const Ray<T>& ray : rays) {
      stats.mean_steps += ray.steps;
      write(out, ray.pixel, shade_background(ray));
      if (geometry) {
        PixelGeometry& g = geometry[ray.pixel];
        g = PixelGeometry{};
        g.t = ray.hit ? static_cast<double>(ray.t) : -1.0;
        g.steps = ray.steps;
        g.evaluations = ray.steps;  // one evaluation per march step
      }
    }
    if (mode_ == RenderMode::HitMask) {
      for (const Ray<T>& ray : rays) write(out, ray.pixel, V(ray.hit ? T(1) : T(0)), false);
      return;
    }
    if (mode_ == RenderMode::Heatmap) {
      for (const Ray<T>& ray : rays) {
        T s = static_cast<T>(ray.steps) / static_cast<T>(r_.march.max_steps);
        write(out, ray.pixel, {std::min(T(1), T(2) * s), std::max(T(0), T(2) * s - T(1)), T(0)}, false);
      }
      return;
    }
    std::vector<Ray<T>> hits;
    for (const Ray<T>& ray : rays)
      if (ray.hit) hits.push_back(ray);
    // Per hit: the evaluations its normal, shadow rays and occlusion took (added to its pixel below).
    std::vector<int> evals(hits.size(), 0);
    std::vector<int> shadow_steps(hits.size(), 0), shadow_rays(hits.size(), 0);  // per hit, all lights together
    std::vector<T> shadow_sum(hits.size(), T(0));
    std::vector<V> pos(hits.size()), n(hits.size());
    std::vector<T> slope(hits.size(), T(1));
    for (std::size_t i = 0; i < hits.size(); ++i) pos[i] = hits[i].ro + hits[i].rd * hits[i].t;
    normals(pos, n, slope, evals, stats);
    std::vector<V> color(hits.size());
    if (r_.shading == Shading::Normals) {
      for (std::size_t i = 0; i < hits.size(); ++i) color[i] = V(T(0.5)) + n[i] * T(0.5);
    } else {
      std::vector<T> ambient(hits.size(), static_cast<T>(r_.ambient));
      if (r_.ambient_occlusion) occlusion(pos, n, slope, ambient, evals, stats);
      const std::vector<V> albedo = albedos(pos);
      for (std::size_t i = 0; i < hits.size(); ++i) color[i] = albedo[i] * ambient[i];
      for (const Light& l : r_.lights) {
        double len = std::sqrt(l.direction[0] * l.direction[0] + l.direction[1] * l.direction[1] + l.direction[2] * l.direction[2]);
        V dir = to_v<T>({l.direction[0] / len, l.direction[1] / len, l.direction[2] / len});
        V light_color = to_v<T>({l.color[0] * l.intensity, l.color[1] * l.intensity, l.color[2] * l.intensity});
        std::vector<T> shadow(hits.size(), T(1));
        if (r_.shadows != Shadows::None) {
          shadows(pos, n, dir, shadow, evals, shadow_steps, stats);
          for (std::size_t i = 0; i < hits.size(); ++i)
            if (cpu::dot(n[i], dir) > T(0)) ++shadow_rays[i], shadow_sum[i] += shadow[i];  // the rays traced
        }
        for (std::size_t i = 0; i < hits.size(); ++i)
          color[i] = color[i] + albedo[i] * light_color * (std::max(cpu::dot(n[i], dir), T(0)) * shadow[i]);
      }
    }
    if (r_.fog)
      for (std::size_t i = 0; i < hits.size(); ++i)
        color[i] = mix(color[i], to_v<T>(r_.fog_color), T(1) - std::exp(-static_cast<T>(r_.fog_density) * hits[i].t));
    for (std::size_t i = 0; i < hits.size(); ++i) write(out, hits[i].pixel, color[i]);
    if (geometry)
      for (std::size_t i = 0; i < hits.size(); ++i) {
        PixelGeometry& g = geometry[hits[i].pixel];
        g.normal[0] = static_cast<double>(n[i].x);
        g.normal[1] = static_cast<double>(n[i].y);
        g.normal[2] = static_cast<double>(n[i].z);
        g.evaluations += evals[i];
        g.shadow_steps = shadow_steps[i];
        g.shadow_rays = shadow_rays[i];
        g.shadow = static_cast<double>(shadow_sum[i]);
      }
  }

 private:
  Evaluator<T> eval_;
  // The shader's sceneColor (no culling, as it is written), for scenes with colour only.
  std::unique_ptr<Evaluator<Coloured<T>>> colour_eval_;
  const RenderSettings& r_;

  // The lit shading's albedo at each hit: sceneColor(pos), or the default grey.
  std::vector<V> albedos(const std::vector<V>& pos) const {
    std::vector<V> out(pos.size(), V(static_cast<T>(kDefaultColour[0]), static_cast<T>(kDefaultColour[1]), static_cast<T>(kDefaultColour[2])));
    if (!colour_eval_) return out;
    std::vector<glm::dvec3> points;
    points.reserve(pos.size());
    for (const V& q : pos) points.emplace_back(q.x, q.y, q.z);  // exact: T widens to double and back
    // One thread: the rows are already split over the threads.
    const std::vector<ColourSample> c = colours_at(*colour_eval_, points, 1);
    for (std::size_t i = 0; i < pos.size(); ++i)
      out[i] = V(static_cast<T>(c[i].colour.x), static_cast<T>(c[i].colour.y), static_cast<T>(c[i].colour.z));
    return out;
  }
  RenderMode mode_;
  int width_, height_;
  T step_scale_;
  bool occlusion_slope_;  // the shader's occlusion_slope: lit, occlusion, a field with divided parts
  T gradient_scale_;      // the normal's difference vector over the gradient (the shader's constant)
  std::vector<ClipSide> clip_;  // the full shader's sdfc_clip sides (none: no clipping)

  // The shader's sdfc_clip, operation for operation.
  bool clip_ray(const V& ro, const V& rd, T& t0, T& t1) const {
    for (const auto& s : clip_) {
      T u = s.sign > 0 ? rd[s.axis] : -rd[s.axis];
      T w = s.sign > 0 ? static_cast<T>(s.limit) - ro[s.axis] : static_cast<T>(s.limit) + ro[s.axis];
      if (u > T(1e-20)) t1 = std::min(t1, w / u);
      else if (u < T(-1e-20)) t0 = std::max(t0, w / u);
      else if (w < T(0)) return false;
    }
    return t0 <= t1;
  }

  T epsilon(T t) const {
    T e = static_cast<T>(r_.march.epsilon);
    return r_.march.epsilon_mode == EpsilonMode::Relative ? e * std::max(t, T(1)) : e;
  }

  void distances(const std::vector<V>& p, std::vector<T>& d, CpuRenderStats& stats) {
    d.resize(p.size());
    eval_.distances(p.data(), p.size(), d.data());
    stats.evaluations += static_cast<double>(p.size());
  }

  // The shader's loop, for all rays at once: each step evaluates every ray still marching.
  void march(std::vector<Ray<T>>& rays, CpuRenderStats& stats) {
    const T max_distance = static_cast<T>(r_.march.max_distance);
    const bool relaxed = r_.march.method == MarchMethod::Relaxed;
    std::vector<std::size_t> active;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      rays[i].t = T(0);
      rays[i].t_end = max_distance;
      rays[i].relax = {relaxed ? static_cast<T>(r_.march.relaxation) : T(1), T(0), T(0)};
      // A ray that misses the scene's box takes no step.
      if (clip_.empty() || clip_ray(rays[i].ro, rays[i].rd, rays[i].t, rays[i].t_end)) active.push_back(i);
    }
    std::vector<V> p;
    std::vector<T> d;
    for (int i = 0; i < r_.march.max_steps && !active.empty(); ++i) {
      p.resize(active.size());
      for (std::size_t k = 0; k < active.size(); ++k) p[k] = rays[active[k]].ro + rays[active[k]].rd * rays[active[k]].t;
      distances(p, d, stats);
      std::size_t kept = 0;
      for (std::size_t k = 0; k < active.size(); ++k) {
        Ray<T>& ray = rays[active[k]];
        ray.steps = i + 1;
        const T r = step_scale_ == T(1) ? d[k] : d[k] * step_scale_;
        if (relaxed && ray.relax.back(r, ray.t)) {
          active[kept++] = active[k];
          continue;
        }
        if (d[k] < epsilon(ray.t)) {
          ray.hit = true;
          continue;
        }
        if (relaxed) {
          if (!ray.relax.advance(r, ray.t, ray.t_end)) continue;
        } else {
          ray.t += r;
          if (ray.t > ray.t_end) continue;
        }
        active[kept++] = active[k];
      }
      active.resize(kept);
    }
  }

  // The unit normals and, as the shader's sdfc_normal_and_slope, the gradient norms (1 for a miss).
  void normals(const std::vector<V>& pos, std::vector<V>& n, std::vector<T>& slope, std::vector<int>& evals, CpuRenderStats& stats) {
    const T h = static_cast<T>(r_.march.normal_step);
    std::vector<V> offsets;
    switch (r_.march.normals) {
      case NormalMethod::Forward: offsets = {V(0), V(h, 0, 0), V(0, h, 0), V(0, 0, h)}; break;
      case NormalMethod::Central: offsets = {V(h, 0, 0), V(-h, 0, 0), V(0, h, 0), V(0, -h, 0), V(0, 0, h), V(0, 0, -h)}; break;
      case NormalMethod::Tetrahedral:
        offsets = {V(1, -1, -1) * h, V(-1, -1, 1) * h, V(-1, 1, -1) * h, V(1, 1, 1) * h};
        break;
    }
    std::vector<std::vector<T>> d(offsets.size());
    std::vector<V> p(pos.size());
    for (std::size_t o = 0; o < offsets.size(); ++o) {
      for (std::size_t i = 0; i < pos.size(); ++i) p[i] = pos[i] + offsets[o];
      distances(p, d[o], stats);
    }
    for (std::size_t i = 0; i < pos.size(); ++i) {
      evals[i] += static_cast<int>(offsets.size());
      V g;
      switch (r_.march.normals) {
        case NormalMethod::Forward: g = V(d[1][i] - d[0][i], d[2][i] - d[0][i], d[3][i] - d[0][i]); break;
        case NormalMethod::Central: g = V(d[0][i] - d[1][i], d[2][i] - d[3][i], d[4][i] - d[5][i]); break;
        case NormalMethod::Tetrahedral:
          g = V(1, -1, -1) * d[0][i] + V(-1, -1, 1) * d[1][i] + V(-1, 1, -1) * d[2][i] + V(1, 1, 1) * d[3][i];
          break;
      }
      T l = cpu::length(g);
      n[i] = l > T(0) ? g / l : V(0, 1, 0);
      slope[i] = l > T(0) ? l / gradient_scale_ : T(1);
    }
  }

  void shadows(const std::vector<V>& pos, const std::vector<V>& n, V dir, std::vector<T>& out, std::vector<int>& evals,
               std::vector<int>& shadow_steps, CpuRenderStats& stats) {
    std::vector<V> ro(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) ro[i] = pos[i] + n[i] * T(0.002);
    std::vector<T> t(pos.size(), T(0.01)), res(pos.size(), T(1));
    const bool soft = r_.shadows == Shadows::Soft;
    const T k = static_cast<T>(r_.shadow_softness), max_distance = static_cast<T>(r_.march.max_distance);
    const T max_step = static_cast<T>(static_cast<float>(r_.march.shadow_max_step));  // the shader's float literal
    const T shadow_epsilon = static_cast<T>(r_.march.hard_shadow_epsilon());
    // Shadow rays end where they leave the scene's box; one that misses it is lit.
    std::vector<T> t_end(pos.size(), max_distance);
    std::vector<std::size_t> active;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      // As the shader: no shadow ray from a surface that faces away from the light (its light is 0).
      if (!(cpu::dot(n[i], dir) > T(0))) continue;
      T t_start = T(0);
      if (clip_.empty() || clip_ray(ro[i], dir, t_start, t_end[i])) active.push_back(i);
    }
    // The shader's sdfc_shadow: the march's step factor, relaxed hard shadows as sdfc_march relaxes.
    const bool relaxed = !soft && r_.march.method == MarchMethod::Relaxed;
    std::vector<RelaxedStep<T>> relax(pos.size(), {relaxed ? static_cast<T>(r_.march.relaxation) : T(1), T(0), T(0)});
    std::vector<V> p;
    std::vector<T> h;
    for (int i = 0; i < r_.march.shadow_steps && !active.empty(); ++i) {
      p.resize(active.size());
      for (std::size_t a = 0; a < active.size(); ++a) p[a] = ro[active[a]] + dir * t[active[a]];
      distances(p, h, stats);
      stats.shadow_evaluations += static_cast<double>(p.size());
      std::size_t kept = 0;
      for (std::size_t a = 0; a < active.size(); ++a) {
        std::size_t j = active[a];
        ++evals[j];  // this hit's shadow ray took one evaluation this step
        ++shadow_steps[j];
        const T safe = step_scale_ == T(1) ? h[a] : h[a] * step_scale_;
        if (!soft) {
          if (relaxed && relax[j].back(safe, t[j])) {
            active[kept++] = j;
            continue;
          }
          if (h[a] < shadow_epsilon) {
            res[j] = T(0);
            continue;
          }
          if (relaxed) {
            if (!relax[j].advance(safe, t[j], t_end[j])) continue;
          } else {
            t[j] += safe;
            if (t[j] > t_end[j]) continue;
          }
        } else {
          res[j] = std::min(res[j], k * h[a] / t[j]);
          t[j] += std::min(std::max(safe, T(0.01)), max_step);
          if (res[j] < T(0.001) || t[j] > t_end[j]) continue;
        }
        active[kept++] = j;
      }
      active.resize(kept);
    }
    for (std::size_t i = 0; i < pos.size(); ++i) out[i] = soft ? clamp01(res[i]) : res[i];
  }

  // As the shader's sdfc_ambient_occlusion; where the field has divided parts, value / slope.
  void occlusion(const std::vector<V>& pos, const std::vector<V>& n, const std::vector<T>& slope, std::vector<T>& ambient,
                 std::vector<int>& evals, CpuRenderStats& stats) {
    std::vector<T> occ(pos.size(), T(0));
    T sca = T(1);
    std::vector<V> p(pos.size());
    std::vector<T> d;
    for (int i = 0; i < 5; ++i) {
      T h = T(0.01) + T(0.03) * static_cast<T>(i);
      for (std::size_t j = 0; j < pos.size(); ++j) p[j] = pos[j] + n[j] * h;
      distances(p, d, stats);
      for (std::size_t j = 0; j < pos.size(); ++j) occ[j] += (h - (occlusion_slope_ ? d[j] / slope[j] : d[j])) * sca;
      sca *= T(0.95);
    }
    for (std::size_t j = 0; j < pos.size(); ++j) {
      ambient[j] *= clamp01(T(1) - T(3) * occ[j]);
      evals[j] += 5;
    }
  }

  V shade_background(const Ray<T>& ray) const {
    return mix(to_v<T>(r_.background_bottom), to_v<T>(r_.background_top), T(0.5) + T(0.5) * ray.rd.y);
  }

  static void write(unsigned char* out, std::size_t pixel, V c, bool gamma = true) {
    T rgb[3] = {c.x, c.y, c.z};
    for (int k = 0; k < 3; ++k) {
      T v = clamp01(rgb[k]);
      if (gamma) v = std::pow(v, T(0.4545));
      out[pixel * 4 + static_cast<std::size_t>(k)] = static_cast<unsigned char>(std::lround(v * T(255)));
    }
    out[pixel * 4 + 3] = 255;
  }
};

// Bands of rows over a pool of threads, each with its own evaluator.
template <typename T>
void render_bands(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
                  const CpuRenderOptions& options, unsigned char* image, PixelGeometry* geometry, CpuRenderStats* stats) {
  unsigned threads = options.threads;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(height));
  std::vector<CpuRenderStats> per(threads);
  std::vector<std::thread> pool;
  std::atomic<int> next_row{0};
  const int band = 8;  // rows per work item: small enough to balance, large enough to batch
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      RowRenderer<T> rr(m, r, mode, width, height, options.param_overrides);
      for (int y = next_row.fetch_add(band); y < height; y = next_row.fetch_add(band)) {
        int y1 = std::min(height, y + band);
        std::size_t first = static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
        rr.render_rows(y, y1, image + first * 4, geometry ? geometry + first : nullptr, per[t]);
      }
    });
  }
  for (auto& th : pool) th.join();
  if (stats) {
    *stats = {};
    for (const auto& s : per) {
      stats->mean_steps += s.mean_steps;
      stats->evaluations += s.evaluations;
      stats->shadow_evaluations += s.shadow_evaluations;
    }
    stats->mean_steps /= static_cast<double>(width) * height;
  }
}

}  // namespace

std::vector<unsigned char> render_cpu(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
                                      const CpuRenderOptions& options, CpuRenderStats* stats) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<unsigned char> image(pixels * 4);
  PixelGeometry* geometry = nullptr;
  if (options.geometry) {
    options.geometry->assign(pixels, PixelGeometry{});
    geometry = options.geometry->data();
  }
  if (options.precision == Precision::Double)
    render_bands<double>(m, r, mode, width, height, options, image.data(), geometry, stats);
  else
    render_bands<float>(m, r, mode, width, height, options, image.data(), geometry, stats);
  return image;
}

std::vector<unsigned char> render_cpu(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
                                      CpuRenderStats* stats, unsigned threads,
                                      const std::vector<std::vector<double>>& param_overrides) {
  CpuRenderOptions options;
  options.threads = threads;
  options.param_overrides = param_overrides;
  return render_cpu(m, r, mode, width, height, options, stats);
}

bool write_png(const std::string& path, const std::vector<unsigned char>& rgba, int width, int height) {
  // "-" is standard output; either way a write that fails (a full disk, /dev/full) is reported.
  std::FILE* f = path == "-" ? stdout : std::fopen(path.c_str(), "wb");
  if (!f) return false;
  auto put = [](void* file, void* data, int size) { std::fwrite(data, 1, static_cast<std::size_t>(size), static_cast<std::FILE*>(file)); };
  bool ok = stbi_write_png_to_func(put, f, width, height, 4, rgba.data(), width * 4) != 0;
  ok = std::fflush(f) == 0 && !std::ferror(f) && ok;
  if (f != stdout) ok = std::fclose(f) == 0 && ok;
  return ok;
}

}  // namespace sdfc::render
