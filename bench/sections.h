#pragma once
// The benchmark sections `sdfc bench` runs; each writes its CSV (and gnuplot script) into the output
// folder and appends its Markdown tables to the summary.
#include <ostream>
#include <string>

#include "bench_support.h"
#include "gl/context.h"

namespace sdfc::bench {

// What a section hands back to the driver: Markdown for the summary, and plot scripts to run.
struct SectionReport {
  std::string markdown;
  std::vector<std::string> gnuplot_scripts;  // paths of .gp files in the output folder
};

// 1. Frame time against ball count and fractal depth, generated shader vs a hand-written baseline.
SectionReport run_frames(const BenchOptions& o, gl::HeadlessContext& ctx, std::ostream& progress);
// 2. Accuracy against time over the march settings, against a double-precision reference.
SectionReport run_accuracy(const BenchOptions& o, gl::HeadlessContext& ctx, std::ostream& progress);
// 3. Interpreter throughput against a native -O2 function of the same scene.
SectionReport run_interp(const BenchOptions& o, std::ostream& progress);
// 4. Compile time against graph size.
SectionReport run_compile(const BenchOptions& o, std::ostream& progress);
// 5. What bounds culling buys: the generated city (10 to 10,000 objects) and the balls (1 to 1024),
// culled vs unculled (and vs the hand-written balls shader): frame, link and whole-render time,
// steps and evaluations per pixel, interpreter throughput.
SectionReport run_culling(const BenchOptions& o, gl::HeadlessContext& ctx, std::ostream& progress);
// 6. Physics on the scene: step time against ball count with and without collision with the scene,
// and the scene queries per step.
SectionReport run_physics(const BenchOptions& o, std::ostream& progress);

}  // namespace sdfc::bench
