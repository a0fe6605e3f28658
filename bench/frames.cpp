// Section 1: the seed report's two curves. Frame time against ball count (bouncy balls, positions
// from the Bullet runtime after a second of simulation) and against fractal depth, for the generated
// shader and the hand-written seed-style baseline (bench/seed_shaders.cpp), drawn headless through
// the same GL path as `sdfc render`. Steps and evaluations per pixel come from the CPU twin of the
// shader at a smaller size (the two shaders march the same way, so they take the same steps).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <tuple>

#include "driver.h"
#include "image_metrics.h"
#include "passes/pass.h"
#include "physics/shader_state.h"
#include "physics/world.h"
#include "render/cpu_renderer.h"
#include "gl/image_renderer.h"
#include "sections.h"
#include "seed_shaders.h"

namespace sdfc::bench {

namespace {

constexpr int kMaxBalls = 128;

struct FrameRow {
  std::string scene;
  int size, count;
  Sample generated, baseline;
  double steps = 0, evaluations = 0, difference = 0;
};

// One panel per image size (their frame times differ ninefold), generated and baseline in each.
// frames.csv is sorted by scene, size and count, so each curve's rows are contiguous and gnuplot
// draws them as one line.
std::string gnuplot_script(const std::string& csv, const std::string& png, const std::string& scene, const std::string& xlabel,
                           const std::vector<int>& sizes) {
  std::ostringstream s;
  s << "# Frame time against " << xlabel << " (written by sdfc bench; run gnuplot on it to redraw)\n"
    << "set terminal pngcairo size " << 520 * sizes.size() + 80 << ",520 font ',11' noenhanced\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set key top left\nset grid\nset yrange [0:*]\n"
    << "set xlabel '" << xlabel << "'\nset ylabel 'frame time, ms (median; bars: min to max)'\n"
    << "set multiplot layout 1," << sizes.size() << " title 'sdfc bench: " << scene
    << ", generated shader vs hand-written seed-style baseline'\n";
  for (int size : sizes) {
    s << "set title '" << size << "x" << size << "'\nplot ";
    for (const char* shader : {"generated", "baseline"}) {
      int col = std::string(shader) == "generated" ? 4 : 7;
      if (std::string(shader) == "baseline") s << ", \\\n     ";
      s << "'" << csv << "' every ::1 using (strcol(1) eq '" << scene << "' && $2 == " << size << " ? $3 : 1/0):" << col << ":"
        << col + 1 << ":" << col + 2 << " with yerrorlines lw 2 title '" << shader << "'";
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

}  // namespace

SectionReport run_frames(const BenchOptions& o, gl::HeadlessContext& ctx, std::ostream& progress) {
  const std::vector<int> sizes = o.quick ? std::vector<int>{300} : std::vector<int>{900, 300};
  const std::vector<int> counts = o.quick ? std::vector<int>{1, 8, 32, 64, 128}
                                          : std::vector<int>{1, 2, 4, 8, 16, 24, 32, 40, 48, 64, 80, 96, 128};
  const std::vector<int> depths = o.quick ? std::vector<int>{0, 2, 4, 6, 8} : std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8};
  const int count_size = o.quick ? 64 : 150;  // CPU twin's image for steps and evaluations per pixel
  const int min_runs = 3, max_runs = o.quick ? 5 : 9;
  const double budget = o.quick ? 0.8 : 4.0;  // seconds of timed frame pairs per configuration beyond min_runs

  std::vector<FrameRow> rows;
  Progress p(progress, "frames", static_cast<int>((counts.size() + depths.size()) * sizes.size()));

  // One configuration at every size: the two images are compared (more than 16 levels apart in a
  // channel counts as different: normals by another difference rule shift colours by a few levels,
  // never 16), then the frames are timed in pairs; the CPU twin counted the steps and evaluations.
  auto measure = [&](const std::string& scene, const std::string& label, int count, gl::ImageRenderer& generated,
                     gl::ImageRenderer& baseline, const render::CpuRenderStats& stats) {
    for (int size : sizes) {
      p.step(label + " " + std::to_string(count) + " at " + std::to_string(size) + "x" + std::to_string(size));
      FrameRow row{scene, size, count, {}, {}};
      row.difference = far_pixel_share(generated.render(size, size), baseline.render(size, size), 16);
      std::tie(row.generated, row.baseline) = time_interleaved([&] { generated.draw_and_finish(size, size); },
                                                               [&] { baseline.draw_and_finish(size, size); }, 1, min_runs,
                                                               max_runs, budget);
      row.steps = stats.mean_steps;
      row.evaluations = stats.evaluations / (double(count_size) * count_size);
      rows.push_back(row);
      p.done(num(row.generated.median * 1e3, 3) + " ms vs " + num(row.baseline.median * 1e3, 3) + " ms");
    }
  };

  // Balls: the example with room for kMaxBalls; the generated shader is compiled once, as the
  // viewer does, and the count is a uniform in both shaders.
  Scene balls = load_example(o, "bouncy_balls", [](nlohmann::json& doc) { doc["params"]["balls"]["max_count"] = kMaxBalls; });
  CompileOptions co;
  co.full_shader = true;
  CompileOutput compiled = compile_scene(balls, co, "bouncy_balls.json");
  gl::ImageRenderer balls_generated(ctx, compiled.glsl, compiled.uniforms);
  BaselineShader seed = seed_balls_shader(balls.render_settings, kMaxBalls,
                                          march_step_factor(balls.render_settings.march, scene_lipschitz(compiled.module)));
  gl::ImageRenderer balls_baseline(ctx, seed.fragment, seed.uniforms);
  const Param& size_param = balls_param(balls, "visible_size");
  const Param& blend_param = balls_param(balls, "blending");
  if (!physics::World::create(balls, 1))
    throw BenchInputError(balls.file + " has no physics balls (the bench needs the bouncy balls example)");
  balls_baseline.set_uniform_values("visibleSize", {static_cast<float>(size_param.default_value.at(0))});
  balls_baseline.set_uniform_values("blending", {static_cast<float>(blend_param.default_value.at(0))});
  for (int n : counts) {
    auto world = physics::World::create(balls, 1);
    world->set_ball_count(n);
    world->run_steps(120, 0);  // one second at the scene's 120 Hz step: a settling, bouncing pile
    for (const auto& u : physics::shader_uniforms(*world, compiled.uniforms)) {
      balls_generated.set_uniform_values(u.name, u.values);
      if (u.name == param_uniform_name("balls")) balls_baseline.set_uniform_values("ballPos", u.values);  // kMaxBalls of them too
    }
    balls_baseline.set_uniform_values("ballCount", {static_cast<float>(n)});
    render::CpuRenderStats stats;
    render::render_cpu(compiled.module, balls.render_settings, RenderMode::Shaded, count_size, count_size, &stats, 0,
                       physics::param_overrides(*world, balls.params.size()));
    measure("balls", "balls", n, balls_generated, balls_baseline, stats);
  }

  // Fractal: depth is structural (a static param), so the generated shader is compiled per depth
  // with the iterations unrolled; the baseline loops over a uniform, as the report's GUI did.
  Scene fractal0 = load_example(o, "fractal");
  BaselineShader seed_fractal = seed_fractal_shader(
      fractal0.render_settings, march_step_factor(fractal0.render_settings.march, scene_lipschitz(optimize(lower_scene(fractal0)))));
  gl::ImageRenderer fractal_baseline(ctx, seed_fractal.fragment, seed_fractal.uniforms);
  for (int depth : depths) {
    Scene fractal = load_example(o, "fractal", [&](nlohmann::json& doc) { doc["params"]["iterations"]["default"] = depth; });
    CompileOutput fc = compile_scene(fractal, co, "fractal.json");
    gl::ImageRenderer generated(ctx, fc.glsl, fc.uniforms);
    fractal_baseline.set_uniform_values("fractalIteration", {static_cast<float>(depth)});
    render::CpuRenderStats stats;
    render::render_cpu(fc.module, fractal.render_settings, RenderMode::Shaded, count_size, count_size, &stats);
    measure("fractal", "fractal depth", depth, generated, fractal_baseline, stats);
  }

  std::stable_sort(rows.begin(), rows.end(), [](const FrameRow& a, const FrameRow& b) {
    return std::tie(a.scene, b.size, a.count) < std::tie(b.scene, a.size, b.count);  // larger images first
  });
  CsvWriter csv(o.out_dir + "/frames.csv",
                {"scene", "size", "count", "generated_ms", "generated_min_ms", "generated_max_ms", "baseline_ms", "baseline_min_ms",
                 "baseline_max_ms", "runs", "baseline_over_generated", "generated_fps", "steps_per_pixel", "evaluations_per_pixel",
                 "image_difference"});
  std::ostringstream md;
  md << "Frame time, medians (min to max) in ms; ratio = baseline / generated (above 1: the generated shader is faster). "
     << "Steps and sceneSDF evaluations per pixel from the CPU twin at " << count_size << "x" << count_size
     << "; \"differs\" is the share of pixels more than 16 levels apart between the two shaders' images.\n\n";
  for (const char* scene : {"balls", "fractal"}) {
    md << "| " << (std::string(scene) == "balls" ? "balls" : "depth") << " | size | generated ms | baseline ms | ratio | fps | steps/px | evals/px | differs |\n"
       << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const FrameRow& r : rows) {
      if (r.scene != scene) continue;
      double ratio = r.baseline.median / r.generated.median;
      csv.row({r.scene, std::to_string(r.size), std::to_string(r.count), num(r.generated.median * 1e3), num(r.generated.min * 1e3),
               num(r.generated.max * 1e3), num(r.baseline.median * 1e3), num(r.baseline.min * 1e3), num(r.baseline.max * 1e3),
               std::to_string(r.generated.runs), num(ratio, 4), num(1.0 / r.generated.median, 4), num(r.steps, 4),
               num(r.evaluations, 4), num(r.difference, 3)});
      md << "| " << r.count << " | " << r.size << " | " << num(r.generated.median * 1e3, 4) << " (" << num(r.generated.min * 1e3, 3)
         << "–" << num(r.generated.max * 1e3, 3) << ") | " << num(r.baseline.median * 1e3, 4) << " (" << num(r.baseline.min * 1e3, 3)
         << "–" << num(r.baseline.max * 1e3, 3) << ") | " << num(ratio, 3) << "x | " << num(1.0 / r.generated.median, 3) << " | "
         << num(r.steps, 3) << " | " << num(r.evaluations, 3) << " | " << num(r.difference * 100, 2) << "% |\n";
      if (r.difference > 0.02)
        progress << "frames: warning: the baseline's " << r.scene << " image at " << r.count << " differs from the generated one on "
                 << num(r.difference * 100, 3) << "% of pixels; its ratio compares different pictures\n";
    }
    md << "\n";
  }
  SectionReport report;
  report.markdown = md.str();
  for (const auto& [scene, label] : {std::pair<std::string, std::string>{"balls", "ball count"}, {"fractal", "fractal iterations"}}) {
    std::string gp = o.out_dir + "/frames_" + scene + ".gp";
    write_text_file(gp, gnuplot_script("frames.csv", "frames_" + scene + ".png", scene, label, sizes));
    report.gnuplot_scripts.push_back(gp);
  }
  return report;
}

}  // namespace sdfc::bench
