#pragma once
// Accuracy of a render against a reference render of the same view: what the accuracy sweep reports.
// Pure functions over images, so the tests can hold them to known answers.
#include <array>
#include <utility>
#include <vector>

namespace sdfc::bench {

// Per pixel, rows top to bottom: the hit distance (-1: no hit), the unit normal at the hit, the
// march steps.
struct GeometryImage {
  int width = 0, height = 0;
  std::vector<double> t;
  std::vector<std::array<double, 3>> normal;
  std::vector<double> steps;
};

struct AccuracyErrors {
  double mask_mismatch = 0;     // fraction of pixels where one render hits and the other does not
  double depth_median = 0;      // |t - t_ref| / t_ref over pixels both hit: median
  double depth_p95 = 0;         // ... 95th percentile
  double normal_mean_deg = 0;   // angle between normals over pixels both hit: mean, degrees
  double normal_p95_deg = 0;    // ... 95th percentile
  double color_mean = 0;        // mean |channel difference| over all pixels and RGB, in [0, 1]
  double color_far = 0;         // fraction of pixels with a channel more than 8 levels (of 255) off
  double steps_mean = 0;        // mean march steps per pixel of the tested render
};

// The share of pixels of two RGBA8 images (same size) with an RGB channel more than `levels` apart.
double far_pixel_share(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, int levels);

// Throws std::invalid_argument when the images' sizes differ.
AccuracyErrors compare_to_reference(const GeometryImage& reference, const GeometryImage& test,
                                    const std::vector<unsigned char>& reference_rgba, const std::vector<unsigned char>& test_rgba);

// The q-quantile (0..1) of the values by nearest rank; 0 for none.
double quantile(std::vector<double> values, double q);

// For points (cost, error), both to be minimized: true for each point no other point beats or
// equals in both with at least one strictly better (the Pareto front).
std::vector<bool> pareto_front(const std::vector<std::pair<double, double>>& points);

}  // namespace sdfc::bench
