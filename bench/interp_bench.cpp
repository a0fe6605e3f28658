// Interpreter throughput on the seed report's fractal: points per second for scalar calls, batched
// single-threaded, batched over all cores, against a hand-written native C++ function of the same
// scene compiled at -O2 (the physical limit for the CPU path). Medians of repeated runs, and every
// figure as a ratio against the native baseline measured in the same run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "driver.h"
#include "eval/eval.h"

using namespace sdfc;
using Clock = std::chrono::steady_clock;

namespace {

// The fractal of examples/fractal.json by hand, in the seed report's style.
float box(float x, float y, float z, float b) {
  float qx = std::fabs(x) - b, qy = std::fabs(y) - b, qz = std::fabs(z) - b;
  float ox = std::max(qx, 0.0f), oy = std::max(qy, 0.0f), oz = std::max(qz, 0.0f);
  return std::sqrt(ox * ox + oy * oy + oz * oz) + std::min(std::max(qx, std::max(qy, qz)), 0.0f);
}
float rep(float x, float c) { return x + 0.5f * c - c * std::floor((x + 0.5f * c) / c) - 0.5f * c; }
float native_fractal(float x, float y, float z) {
  float d = box(x, y - 4.0f, z, 4.0f);
  float s = 1.0f;
  for (int i = 0; i < 4; ++i) {
    float c = 4.0f;
    float px = x / s, py = y / s, pz = z / s;
    d = std::max(d, -box(rep(px, c), rep(py, c), rep(pz, c), 1.0f) * s);
    s *= 0.5f;
  }
  return std::min(d, y + 1.1f);
}

template <typename F>
double median_seconds(int runs, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) {
    auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const std::size_t n = quick ? 200000 : 1000000;
  const int runs = quick ? 3 : 7;
  DiagnosticSink sink("fractal.json");
  Scene scene;
  if (!load_scene_file(std::string(SDFC_SOURCE_DIR) + "/examples/fractal.json", sink, scene)) {
    std::fputs(sink.format_all().c_str(), stderr);
    return 1;
  }
  Module m = optimize(lower_scene(scene));
  Evaluator<float> e(m);
  std::vector<cpu::V3<float>> pts(n);
  std::uint64_t s = 12345;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(static_cast<double>(s >> 40) * (1.0 / 16777216.0)) * 16.0f - 8.0f;
  };
  for (auto& p : pts) p = {u(), u() + 4.0f, u()};
  std::vector<float> out(n);
  volatile float sink_value = 0;
  double native = median_seconds(runs, [&] {
    for (std::size_t i = 0; i < n; ++i) out[i] = native_fractal(pts[i].x, pts[i].y, pts[i].z);
    sink_value = out[n / 2];
  });
  double scalar = median_seconds(runs, [&] {
    for (std::size_t i = 0; i < n; ++i) out[i] = e.distance(pts[i]);
    sink_value = out[n / 2];
  });
  double batched = median_seconds(runs, [&] { e.distances(pts.data(), n, out.data()); });
  double threaded = median_seconds(runs, [&] { e.distances_parallel(pts.data(), n, out.data()); });
  // The interpreter and the native function compute the same field: check before reporting.
  double worst = 0;
  for (std::size_t i = 0; i < n; i += 97) worst = std::max(worst, double(std::fabs(out[i] - native_fractal(pts[i].x, pts[i].y, pts[i].z))));
  std::printf("interpreter throughput, examples/fractal.json (4 iterations), %zu points, median of %d runs, %u hardware threads\n",
              n, runs, std::thread::hardware_concurrency());
  std::printf("largest difference interpreter vs native: %.3g\n", worst);
  std::printf("%-28s %12s %14s %12s\n", "evaluator", "seconds", "Mpoints/s", "vs native");
  auto row = [&](const char* name, double t) { std::printf("%-28s %12.4f %14.2f %11.2fx\n", name, t, static_cast<double>(n) / t / 1e6, native / t); };
  row("native C++ -O2 (baseline)", native);
  row("interpreter, scalar calls", scalar);
  row("interpreter, batched", batched);
  row("interpreter, batched, threads", threaded);
  return 0;
}
