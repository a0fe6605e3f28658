#include "image_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace sdfc::bench {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank > 0 ? rank - 1 : 0)];
}

double far_pixel_share(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, int levels) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("internal error: compared images differ in size");
  std::size_t far = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) {
    bool off = false;
    for (std::size_t k = 0; k < 3; ++k) off |= std::abs(int(a[i + k]) - int(b[i + k])) > levels;
    far += off;
  }
  return static_cast<double>(far) / static_cast<double>(a.size() / 4);
}

AccuracyErrors compare_to_reference(const GeometryImage& ref, const GeometryImage& test, const std::vector<unsigned char>& ref_rgba,
                                    const std::vector<unsigned char>& test_rgba) {
  const std::size_t n = static_cast<std::size_t>(ref.width) * static_cast<std::size_t>(ref.height);
  if (test.width != ref.width || test.height != ref.height || ref.t.size() != n || test.t.size() != n ||
      ref.normal.size() != n || test.normal.size() != n || test.steps.size() != n || ref_rgba.size() != n * 4 ||
      test_rgba.size() != n * 4)
    throw std::invalid_argument("internal error: compared renders differ in size");
  AccuracyErrors e;
  std::vector<double> depth, angle;
  std::size_t mismatched = 0;
  double color_sum = 0, steps_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool a = ref.t[i] >= 0, b = test.t[i] >= 0;
    if (a != b) ++mismatched;
    if (a && b) {
      depth.push_back(std::abs(test.t[i] - ref.t[i]) / std::max(ref.t[i], 1e-12));
      const auto& p = ref.normal[i];
      const auto& q = test.normal[i];
      double c = std::clamp(p[0] * q[0] + p[1] * q[1] + p[2] * q[2], -1.0, 1.0);
      // acos loses precision near 1; atan2 of |p x q| and p.q does not (tiny angles matter here).
      double cx = p[1] * q[2] - p[2] * q[1], cy = p[2] * q[0] - p[0] * q[2], cz = p[0] * q[1] - p[1] * q[0];
      angle.push_back(std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), c) * 180.0 / 3.14159265358979323846);
    }
    for (std::size_t k = 0; k < 3; ++k) color_sum += std::abs(int(ref_rgba[i * 4 + k]) - int(test_rgba[i * 4 + k])) / 255.0;
    steps_sum += test.steps[i];
  }
  e.mask_mismatch = static_cast<double>(mismatched) / static_cast<double>(n);
  e.depth_median = quantile(depth, 0.5);
  e.depth_p95 = quantile(depth, 0.95);
  double angle_sum = 0;
  for (double a : angle) angle_sum += a;
  e.normal_mean_deg = angle.empty() ? 0 : angle_sum / static_cast<double>(angle.size());
  e.normal_p95_deg = quantile(angle, 0.95);
  e.color_mean = color_sum / (3.0 * static_cast<double>(n));
  e.color_far = far_pixel_share(ref_rgba, test_rgba, 8);
  e.steps_mean = steps_sum / static_cast<double>(n);
  return e;
}

std::vector<bool> pareto_front(const std::vector<std::pair<double, double>>& points) {
  std::vector<bool> front(points.size(), true);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size() && front[i]; ++j) {
      if (i == j) continue;
      const auto& [ci, ei] = points[i];
      const auto& [cj, ej] = points[j];
      if (cj <= ci && ej <= ei && (cj < ci || ej < ei)) front[i] = false;
    }
  return front;
}

}  // namespace sdfc::bench
