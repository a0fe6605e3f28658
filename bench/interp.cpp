// Section 3: interpreter throughput on the seed report's fractal, in points per second: scalar calls,
// batched single-threaded, batched over all cores (float), and batched in double, against a
// hand-written native C++ function of the same scene compiled at -O2 without contraction (what a
// straightforward compiled function of the scene achieves on one core). Medians of repeated runs, ratios against the native function
// measured in the same run.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "driver.h"
#include "eval/eval.h"
#include "sections.h"

namespace sdfc::bench {

namespace {

// The fractal of examples/fractal.json by hand, in the seed report's style.
float box(float x, float y, float z, float b) {
  float qx = std::fabs(x) - b, qy = std::fabs(y) - b, qz = std::fabs(z) - b;
  float ox = std::max(qx, 0.0f), oy = std::max(qy, 0.0f), oz = std::max(qz, 0.0f);
  return std::sqrt(ox * ox + oy * oy + oz * oz) + std::min(std::max(qx, std::max(qy, qz)), 0.0f);
}
float rep(float x, float c) { return x + 0.5f * c - c * std::floor((x + 0.5f * c) / c) - 0.5f * c; }
// Level i is scaled by s = 0.5^i: the point is multiplied by the exact reciprocal 2^i (what the
// optimized IR does with the folded constants; a division would be extra work the interpreter
// does not do), and the distance by s.
float native_fractal(float x, float y, float z) {
  float d = box(x, y - 4.0f, z, 4.0f);
  float s = 1.0f, inv = 1.0f;
  for (int i = 0; i < 4; ++i) {
    float c = 4.0f;
    float px = x * inv, py = y * inv, pz = z * inv;
    d = std::max(d, -box(rep(px, c), rep(py, c), rep(pz, c), 1.0f) * s);
    s *= 0.5f;
    inv *= 2.0f;
  }
  return std::min(d, y + 1.1f);
}

}  // namespace

SectionReport run_interp(const BenchOptions& o, std::ostream& progress) {
  const std::size_t n = o.quick ? 200000 : 1000000;
  const int runs = o.quick ? 3 : 7;
  Scene scene = load_example(o, "fractal");
  Module m = optimize(lower_scene(scene));
  Evaluator<float> e(m);
  Evaluator<double> ed(m);
  std::vector<cpu::V3<float>> pts(n);
  std::vector<cpu::V3<double>> pts_d(n);
  std::uint64_t s = 12345;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(static_cast<double>(s >> 40) * (1.0 / 16777216.0)) * 16.0f - 8.0f;
  };
  for (std::size_t i = 0; i < n; ++i) {
    pts[i] = {u(), u() + 4.0f, u()};
    pts_d[i] = {pts[i].x, pts[i].y, pts[i].z};
  }
  std::vector<float> out(n);
  std::vector<double> out_d(n);
  volatile float sink_value = 0;
  Progress p(progress, "interp", 5);
  struct Row {
    std::string name;
    Sample time;
  };
  std::vector<Row> rows;
  auto measure = [&](const std::string& name, const std::function<void()>& f) {
    p.step(name);
    rows.push_back({name, time_repeated(f, 1, runs, runs, 0)});
    p.done(num(static_cast<double>(n) / rows.back().time.median / 1e6, 3) + " Mpoints/s");
  };
  measure("native C++ -O2 (baseline)", [&] {
    for (std::size_t i = 0; i < n; ++i) out[i] = native_fractal(pts[i].x, pts[i].y, pts[i].z);
    sink_value = out[n / 2];
  });
  measure("interpreter scalar calls", [&] {
    for (std::size_t i = 0; i < n; ++i) out[i] = e.distance(pts[i]);
    sink_value = out[n / 2];
  });
  measure("interpreter batched double", [&] { ed.distances(pts_d.data(), n, out_d.data()); });
  measure("interpreter batched threads", [&] { e.distances_parallel(pts.data(), n, out.data()); });
  // Last, so `out` holds the batched float results for the check below.
  measure("interpreter batched", [&] { e.distances(pts.data(), n, out.data()); });
  // The interpreter and the native function compute the same field: check before reporting.
  double worst = 0;
  for (std::size_t i = 0; i < n; i += 97) worst = std::max(worst, double(std::fabs(out[i] - native_fractal(pts[i].x, pts[i].y, pts[i].z))));
  if (worst > 0) progress << "interp: warning: the interpreter and the native function differ by up to " << num(worst) << "\n";

  CsvWriter csv(o.out_dir + "/interp.csv", {"evaluator", "seconds", "min_seconds", "max_seconds", "mpoints_per_s", "vs_native"});
  std::ostringstream md;
  md << "examples/fractal.json (4 iterations) at " << n << " random points, median of " << runs << " runs, "
     << std::thread::hardware_concurrency() << " hardware threads; largest difference interpreter vs native: " << num(worst, 3)
     << ".\n\n| evaluator | seconds (min–max) | Mpoints/s | vs native |\n|---|---:|---:|---:|\n";
  const double native = rows.front().time.median;
  for (const Row& r : rows) {
    double mps = static_cast<double>(n) / r.time.median / 1e6;
    csv.row({r.name, num(r.time.median), num(r.time.min), num(r.time.max), num(mps, 4), num(native / r.time.median, 4)});
    md << "| " << r.name << " | " << num(r.time.median, 4) << " (" << num(r.time.min, 3) << "–" << num(r.time.max, 3) << ") | "
       << num(mps, 3) << " | " << num(native / r.time.median, 3) << "x |\n";
  }
  return {md.str() + "\n", {}};
}

}  // namespace sdfc::bench
