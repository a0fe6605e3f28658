// sdfc check and fuzz: generated code held to the interpreter on headless OpenGL.
#include "cli/commands.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <chrono>
#include <memory>

#include "check/sample_points.h"
#include "driver.h"
#include "gl/shader_check.h"

#include "cli/cli_args.h"

namespace sdfc::cli {


int cmd_check(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {}, {"--points", "--seed"});
  if (a.positional.size() != 1) throw UsageError{"check takes one scene file"};
  std::size_t n = count_arg(a, "--points", 200000, 64, 50000000);
  std::uint64_t seed = count_arg(a, "--seed", 1, 0, ~0ull >> 1);
  DiagnosticSink sink(a.positional[0]);
  Scene scene;
  if (!load_scene_file(a.positional[0], sink, scene)) return report(sink);
  std::fputs(sink.format_all().c_str(), stderr);  // warnings
  auto ctx = open_gl();
  if (!ctx) return 4;
  // Progress on standard error, so that the report on standard output stays the same.
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::fprintf(stderr, "check: placing %zu points (near-surface ones by Newton steps on the exact gradient) ...\n", n);
  const CompileOutput compiled = gl::compile_for_check(scene);
  PointSet pts = check_points(compiled.module, n, seed);
  std::fprintf(stderr, "check: points placed in %.1f s; evaluating the shader on %s, the float interpreter and the "
                       "unoptimized IR, and the double reference ...\n",
               elapsed(), ctx->renderer().c_str());
  std::printf("check %s: %zu points (seed %llu): %zu at the origin and axes, %zu random, %zu on fold planes, "
              "%zu on repeat cell borders, %zu near the surface, %zu far\n",
              a.positional[0].c_str(), pts.points.size(), static_cast<unsigned long long>(seed), pts.origin_and_axes,
              pts.random, pts.planes, pts.cell_borders, pts.near_surface, pts.far);
  gl::ShaderCheck r = gl::check_compiled(*ctx, compiled, pts.points);
  std::fprintf(stderr, "check: done in %.1f s\n", elapsed());
  print_out(r.text());
  const std::string few = r.too_few_compared();
  if (r.ok()) std::printf("check passed\n");
  else if (r.any_outside()) std::printf("check FAILED: differences outside the tolerance policy\n");
  else if (!r.shader_not_run.empty()) std::printf("check FAILED: the shader could not be run on this renderer\n");
  else
    std::printf("check FAILED: too few points compared (%s): fewer than %g%% of the points could be compared, so the check "
                "has not held the scene's code to the reference (spec/tolerance.md, \"A check compares\")\n",
                few.c_str(), 100 * kMinComparedShare);
  return r.ok() ? kExitOk : kExitBadInput;
}

int cmd_fuzz(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--no-shrink"}, {"--graphs", "--seed", "--points"});
  if (!a.positional.empty()) throw UsageError{"fuzz takes no scene: it generates them"};
  std::size_t graphs = count_arg(a, "--graphs", 100, 1, 100000000);
  std::uint64_t seed = count_arg(a, "--seed", 1, 0, ~0ull >> 2);
  std::size_t points = count_arg(a, "--points", 2000, 64, 10000000);
  auto ctx = open_gl();
  if (!ctx) return 4;
  std::printf("fuzz: %zu random graphs from seed %llu, %zu points each, renderer %s\n", graphs,
              static_cast<unsigned long long>(seed), points, ctx->renderer().c_str());
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < graphs; ++i) {
    gl::FuzzOutcome r = gl::fuzz_graph(*ctx, seed + i, points, !a.has("--no-shrink"));
    if (!r.ok) {
      std::printf("graph %zu (seed %llu) FAILED: %s\n", i, static_cast<unsigned long long>(r.seed), r.failure.c_str());
      print_out("scene:\n" + r.scene.dump(2) + "\n");
      if (!r.minimal.is_null()) print_out("minimal failing scene:\n" + r.minimal.dump(2) + "\n");
      return kExitBadInput;
    }
    if ((i + 1) % 25 == 0 || i + 1 == graphs) {
      // Progress on standard error (the verdict and any failing scene go to standard output).
      double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "fuzz: %zu/%zu graphs passed (%.1f s, %.1f graphs/s)\n", i + 1, graphs, seconds,
                   static_cast<double>(i + 1) / std::max(seconds, 1e-9));
    }
  }
  std::printf("%zu passed, 0 failed\n", graphs);
  return kExitOk;
}

}  // namespace sdfc::cli
