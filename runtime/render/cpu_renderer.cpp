#include "render/cpu_renderer.h"

#include <stb/stb_image_write.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "eval/eval.h"
#include "passes/pass.h"

namespace sdfc::render {

namespace {

using V = cpu::V3<float>;

V normalize(V v) {
  float l = cpu::length(v);
  return v / l;
}
V cross(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float clamp01(float x) { return std::min(std::max(x, 0.0f), 1.0f); }
V to_v(const std::array<double, 3>& a) { return {static_cast<float>(a[0]), static_cast<float>(a[1]), static_cast<float>(a[2])}; }
V mix(V a, V b, float t) { return a * (1.0f - t) + b * t; }

struct Ray {
  std::size_t pixel;
  V ro, rd;
  float t = 0;
  int steps = 0;
  bool hit = false;
};

class RowRenderer {
 public:
  RowRenderer(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
              const std::vector<std::vector<double>>& overrides)
      : eval_(m, overrides), r_(r), mode_(mode), width_(width), height_(height),
        step_scale_(static_cast<float>(march_step_factor(r.march, scene_lipschitz(m)))) {}

  void render_rows(int y0, int y1, unsigned char* out, CpuRenderStats& stats) {
    V position = to_v(r_.camera_position), target = to_v(r_.camera_target);
    V forward = normalize(target - position);
    V side = cross(forward, V(0, 1, 0));
    V right = cpu::length(side) > 0.0f ? normalize(side) : V(1, 0, 0);
    V up = cross(right, forward);
    float focal = 1.0f / std::tan(static_cast<float>(r_.fov) * 0.0174532924f * 0.5f);
    std::vector<Ray> rays;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width_; ++x) {
        // gl_FragCoord: pixel centres, y from the bottom.
        float fx = static_cast<float>(x) + 0.5f, fy = static_cast<float>(height_ - 1 - y) + 0.5f;
        float ux = (2.0f * fx - static_cast<float>(width_)) / static_cast<float>(height_);
        float uy = (2.0f * fy - static_cast<float>(height_)) / static_cast<float>(height_);
        V rd = normalize(right * ux + up * uy + forward * focal);
        rays.push_back({static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x), position, rd});
      }
    march(rays, stats);
    for (const Ray& ray : rays) {
      stats.mean_steps += ray.steps;
      write(out, ray.pixel, shade_background(ray));
    }
    if (mode_ == RenderMode::HitMask) {
      for (const Ray& ray : rays) write(out, ray.pixel, V(ray.hit ? 1.0f : 0.0f), false);
      return;
    }
    if (mode_ == RenderMode::Heatmap) {
      for (const Ray& ray : rays) {
        float s = static_cast<float>(ray.steps) / static_cast<float>(r_.march.max_steps);
        write(out, ray.pixel, {std::min(1.0f, 2.0f * s), std::max(0.0f, 2.0f * s - 1.0f), 0.0f}, false);
      }
      return;
    }
    std::vector<Ray> hits;
    for (const Ray& ray : rays)
      if (ray.hit) hits.push_back(ray);
    std::vector<V> pos(hits.size()), n(hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i) pos[i] = hits[i].ro + hits[i].rd * hits[i].t;
    normals(pos, n, stats);
    std::vector<V> color(hits.size());
    if (r_.shading == Shading::Normals) {
      for (std::size_t i = 0; i < hits.size(); ++i) color[i] = V(0.5f) + n[i] * 0.5f;
    } else {
      std::vector<float> ambient(hits.size(), static_cast<float>(r_.ambient));
      if (r_.ambient_occlusion) occlusion(pos, n, ambient, stats);
      const V albedo(0.8f);
      for (std::size_t i = 0; i < hits.size(); ++i) color[i] = albedo * ambient[i];
      for (const Light& l : r_.lights) {
        double len = std::sqrt(l.direction[0] * l.direction[0] + l.direction[1] * l.direction[1] + l.direction[2] * l.direction[2]);
        V dir = to_v({l.direction[0] / len, l.direction[1] / len, l.direction[2] / len});
        V light_color = to_v({l.color[0] * l.intensity, l.color[1] * l.intensity, l.color[2] * l.intensity});
        std::vector<float> shadow(hits.size(), 1.0f);
        if (r_.shadows != Shadows::None) shadows(pos, n, dir, shadow, stats);
        for (std::size_t i = 0; i < hits.size(); ++i)
          color[i] = color[i] + albedo * light_color * (std::max(cpu::dot(n[i], dir), 0.0f) * shadow[i]);
      }
    }
    if (r_.fog)
      for (std::size_t i = 0; i < hits.size(); ++i)
        color[i] = mix(color[i], to_v(r_.fog_color), 1.0f - std::exp(-static_cast<float>(r_.fog_density) * hits[i].t));
    for (std::size_t i = 0; i < hits.size(); ++i) write(out, hits[i].pixel, color[i]);
  }

 private:
  Evaluator<float> eval_;
  const RenderSettings& r_;
  RenderMode mode_;
  int width_, height_;
  float step_scale_;

  float epsilon(float t) const {
    float e = static_cast<float>(r_.march.epsilon);
    return r_.march.epsilon_mode == EpsilonMode::Relative ? e * std::max(t, 1.0f) : e;
  }

  void distances(const std::vector<V>& p, std::vector<float>& d, CpuRenderStats& stats) {
    d.resize(p.size());
    eval_.distances(p.data(), p.size(), d.data());
    stats.evaluations += static_cast<double>(p.size());
  }

  // The shader's loop, for all rays at once: each step evaluates every ray still marching.
  void march(std::vector<Ray>& rays, CpuRenderStats& stats) {
    std::vector<std::size_t> active(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) active[i] = i;
    std::vector<V> p;
    std::vector<float> d;
    const float max_distance = static_cast<float>(r_.march.max_distance);
    for (int i = 0; i < r_.march.max_steps && !active.empty(); ++i) {
      p.resize(active.size());
      for (std::size_t k = 0; k < active.size(); ++k) p[k] = rays[active[k]].ro + rays[active[k]].rd * rays[active[k]].t;
      distances(p, d, stats);
      std::size_t kept = 0;
      for (std::size_t k = 0; k < active.size(); ++k) {
        Ray& ray = rays[active[k]];
        ray.steps = i + 1;
        if (d[k] < epsilon(ray.t)) {
          ray.hit = true;
          continue;
        }
        ray.t += step_scale_ == 1.0f ? d[k] : d[k] * step_scale_;
        if (ray.t > max_distance) continue;
        active[kept++] = active[k];
      }
      active.resize(kept);
    }
  }

  void normals(const std::vector<V>& pos, std::vector<V>& n, CpuRenderStats& stats) {
    const float h = static_cast<float>(r_.march.normal_step);
    std::vector<V> offsets;
    std::vector<float> w;  // per offset: which gradient component and weight
    switch (r_.march.normals) {
      case NormalMethod::Forward: offsets = {V(0), V(h, 0, 0), V(0, h, 0), V(0, 0, h)}; break;
      case NormalMethod::Central: offsets = {V(h, 0, 0), V(-h, 0, 0), V(0, h, 0), V(0, -h, 0), V(0, 0, h), V(0, 0, -h)}; break;
      case NormalMethod::Tetrahedral:
        offsets = {V(1, -1, -1) * h, V(-1, -1, 1) * h, V(-1, 1, -1) * h, V(1, 1, 1) * h};
        break;
    }
    std::vector<std::vector<float>> d(offsets.size());
    std::vector<V> p(pos.size());
    for (std::size_t o = 0; o < offsets.size(); ++o) {
      for (std::size_t i = 0; i < pos.size(); ++i) p[i] = pos[i] + offsets[o];
      distances(p, d[o], stats);
    }
    for (std::size_t i = 0; i < pos.size(); ++i) {
      V g;
      switch (r_.march.normals) {
        case NormalMethod::Forward: g = V(d[1][i] - d[0][i], d[2][i] - d[0][i], d[3][i] - d[0][i]); break;
        case NormalMethod::Central: g = V(d[0][i] - d[1][i], d[2][i] - d[3][i], d[4][i] - d[5][i]); break;
        case NormalMethod::Tetrahedral:
          g = V(1, -1, -1) * d[0][i] + V(-1, -1, 1) * d[1][i] + V(-1, 1, -1) * d[2][i] + V(1, 1, 1) * d[3][i];
          break;
      }
      float l = cpu::length(g);
      n[i] = l > 0.0f ? g / l : V(0, 1, 0);
    }
  }

  void shadows(const std::vector<V>& pos, const std::vector<V>& n, V dir, std::vector<float>& out, CpuRenderStats& stats) {
    std::vector<V> ro(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) ro[i] = pos[i] + n[i] * 0.002f;
    std::vector<float> t(pos.size(), 0.01f), res(pos.size(), 1.0f);
    std::vector<std::size_t> active(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) active[i] = i;
    const bool soft = r_.shadows == Shadows::Soft;
    const float k = static_cast<float>(r_.shadow_softness), max_distance = static_cast<float>(r_.march.max_distance);
    std::vector<V> p;
    std::vector<float> h;
    for (int i = 0; i < 128 && !active.empty(); ++i) {
      p.resize(active.size());
      for (std::size_t a = 0; a < active.size(); ++a) p[a] = ro[active[a]] + dir * t[active[a]];
      distances(p, h, stats);
      std::size_t kept = 0;
      for (std::size_t a = 0; a < active.size(); ++a) {
        std::size_t j = active[a];
        if (!soft) {
          if (h[a] < static_cast<float>(r_.march.epsilon)) {
            res[j] = 0.0f;
            continue;
          }
          t[j] += h[a];
          if (t[j] > max_distance) continue;
        } else {
          res[j] = std::min(res[j], k * h[a] / t[j]);
          t[j] += std::min(std::max(h[a], 0.01f), 0.5f);
          if (res[j] < 0.001f || t[j] > max_distance) continue;
        }
        active[kept++] = j;
      }
      active.resize(kept);
    }
    for (std::size_t i = 0; i < pos.size(); ++i) out[i] = soft ? clamp01(res[i]) : res[i];
  }

  void occlusion(const std::vector<V>& pos, const std::vector<V>& n, std::vector<float>& ambient, CpuRenderStats& stats) {
    std::vector<float> occ(pos.size(), 0.0f);
    float sca = 1.0f;
    std::vector<V> p(pos.size());
    std::vector<float> d;
    for (int i = 0; i < 5; ++i) {
      float h = 0.01f + 0.03f * static_cast<float>(i);
      for (std::size_t j = 0; j < pos.size(); ++j) p[j] = pos[j] + n[j] * h;
      distances(p, d, stats);
      for (std::size_t j = 0; j < pos.size(); ++j) occ[j] += (h - d[j]) * sca;
      sca *= 0.95f;
    }
    for (std::size_t j = 0; j < pos.size(); ++j) ambient[j] *= clamp01(1.0f - 3.0f * occ[j]);
  }

  V shade_background(const Ray& ray) const {
    return mix(to_v(r_.background_bottom), to_v(r_.background_top), 0.5f + 0.5f * ray.rd.y);
  }

  static void write(unsigned char* out, std::size_t pixel, V c, bool gamma = true) {
    float rgb[3] = {c.x, c.y, c.z};
    for (int k = 0; k < 3; ++k) {
      float v = clamp01(rgb[k]);
      if (gamma) v = std::pow(v, 0.4545f);
      out[pixel * 4 + static_cast<std::size_t>(k)] = static_cast<unsigned char>(std::lround(v * 255.0f));
    }
    out[pixel * 4 + 3] = 255;
  }
};

}  // namespace

std::vector<unsigned char> render_cpu(const Module& m, const RenderSettings& r, RenderMode mode, int width, int height,
                                      CpuRenderStats* stats, unsigned threads,
                                      const std::vector<std::vector<double>>& param_overrides) {
  std::vector<unsigned char> image(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(height));
  std::vector<CpuRenderStats> per(threads);
  std::vector<std::thread> pool;
  std::atomic<int> next_row{0};
  const int band = 8;  // rows per work item: small enough to balance, large enough to batch
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      RowRenderer rr(m, r, mode, width, height, param_overrides);
      for (int y = next_row.fetch_add(band); y < height; y = next_row.fetch_add(band)) {
        int y1 = std::min(height, y + band);
        rr.render_rows(y, y1, image.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * 4, per[t]);
      }
    });
  }
  for (auto& th : pool) th.join();
  if (stats) {
    *stats = {};
    for (const auto& s : per) {
      stats->mean_steps += s.mean_steps;
      stats->evaluations += s.evaluations;
    }
    stats->mean_steps /= static_cast<double>(width) * height;
  }
  return image;
}

bool write_png(const std::string& path, const std::vector<unsigned char>& rgba, int width, int height) {
  return stbi_write_png(path.c_str(), width, height, 4, rgba.data(), width * 4) != 0;
}

}  // namespace sdfc::render
