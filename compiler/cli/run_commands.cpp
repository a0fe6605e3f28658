// sdfc render, simulate, view and bench: the scene drawn, simulated, shown and measured.
#include "cli/commands.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <cstring>
#include <iostream>

#include "bench.h"
#include "driver.h"
#include "gl/image_renderer.h"
#include "gl/shader_check.h"
#include "physics/shader_state.h"
#include "physics/world.h"
#include "render/cpu_renderer.h"
#include "support/float_format.h"
#include "viewer/viewer.h"

#include "cli/cli_args.h"

namespace sdfc::cli {

namespace {

// What --stats says of a world: its steps, contacts and, with collide_with_scene, the scene queries.
void print_physics_stats(const physics::World& w) {
  const double steps = std::max(1.0, static_cast<double>(w.steps_taken()));
  std::fprintf(stderr, "physics: %lld steps, %lld contact points (%.2f per step), %d resets\n", w.steps_taken(),
               w.total_contact_points(), static_cast<double>(w.total_contact_points()) / steps, w.reset_count());
  if (w.collides_with_scene())
    std::fprintf(stderr, "physics: %lld scene queries (%.2f per step; %d in the last step), %d bodies touching the scene\n",
                 w.total_scene_queries(), static_cast<double>(w.total_scene_queries()) / steps, w.scene_queries(),
                 w.scene_contacts());
  else
    std::fprintf(stderr, "physics: no collision with the scene (physics.collide_with_scene is off)\n");
}

}  // namespace

int cmd_render(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--heatmap", "--cpu", "--stats", "--no-cull"},
                     {"--output", "--width", "--height", "--time", "--seed"});
  if (a.positional.size() != 1) throw UsageError{"render takes one scene file"};
  if (!a.has("--output")) throw UsageError{"render needs -o OUT.png"};
  int width = static_cast<int>(count_arg(a, "--width", 640, 1, 16384));
  int height = static_cast<int>(count_arg(a, "--height", 480, 1, 16384));
  DiagnosticSink sink(a.positional[0]);
  Scene scene;
  if (!load_scene_file(a.positional[0], sink, scene)) return report(sink);
  std::fputs(sink.format_all().c_str(), stderr);  // warnings
  CompileOptions o;
  o.full_shader = true;
  o.mode = a.has("--heatmap") ? RenderMode::Heatmap : RenderMode::Shaded;
  o.cull = !a.has("--no-cull");
  if (!o.cull) scene.render_settings.cull = false;  // the CPU twin too
  CompileOutput out = compile_scene(scene, o, base_name(a.positional[0]));
  // Physics: a world only when the scene declares bodies; --time steps it before drawing.
  double sim_time = 0;
  if (a.has("--time")) {
    char* end = nullptr;
    std::string t = a.get("--time");
    sim_time = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(sim_time) || sim_time < 0 || sim_time > 3600)
      throw UsageError{"--time needs seconds from 0 to 3600, not '" + t + "'"};
  }
  std::uint64_t seed = count_arg(a, "--seed", 1, 0, ~0ull >> 1);
  auto world = physics::World::create(scene, seed);
  std::vector<std::vector<double>> overrides;
  if (world) {
    auto steps = static_cast<int>(std::floor(sim_time / world->settings().time_step + 1e-9));
    world->run_steps(steps, 0);
    for (const auto& r : world->reports()) std::fprintf(stderr, "physics: %s\n", r.c_str());
    overrides = physics::param_overrides(*world, scene.params.size());
    if (a.has("--stats")) {
      std::fprintf(stderr, "physics: %d bodies, %d steps to t=%s\n", world->ball_count() + world->body_count(), steps,
                   shortest_double(world->simulated_time()).c_str());
      print_physics_stats(*world);
    }
  } else if (a.has("--stats")) {
    std::fprintf(stderr, "physics: none\n");
  }
  // Params animated by time take their value at --time T (at 0, their defaults).
  std::vector<std::pair<std::string, double>> animated;
  for (std::size_t i = 0; i < scene.params.size(); ++i)
    if (scene.params[i].animated()) {
      overrides.resize(scene.params.size());
      overrides[i] = {scene.params[i].value_at(sim_time)};
      animated.push_back({param_uniform_name(scene.params[i].name), overrides[i][0]});
    }
  std::vector<unsigned char> image;
  std::string renderer;
  if (a.has("--cpu")) {
    render::CpuRenderStats stats;
    // An empty override means "the param's default" to the evaluator; no active balls (the GL count
    // uniform at 0) is an empty array, so the CPU twin gets a module whose default is empty.
    Module cpu_module = out.module;
    if (world && world->settings().balls.param >= 0 && world->ball_count() == 0)
      cpu_module.params[static_cast<std::size_t>(world->settings().balls.param)].default_value.clear();
    image = render::render_cpu(cpu_module, scene.render_settings, o.mode, width, height, &stats, 0, overrides);
    renderer = "CPU interpreter (float)";
    if (a.has("--stats"))
      std::fprintf(stderr, "steps per pixel %.2f, sceneSDF evaluations %.0f (%.2f per pixel)\n", stats.mean_steps,
                   stats.evaluations, stats.evaluations / (double(width) * height));
  } else {
    auto ctx = open_gl();
    if (!ctx) return 4;
    const int max_steps = scene.render_settings.march.max_steps;
    if (const int cut = gl::march_steps_before_cut(*ctx, out.loop_iterations, max_steps))
      std::fprintf(stderr,
                   "sdfc: warning: on %s a pixel whose ray takes more than %d of the march's %d steps (fewer with "
                   "normals, shadows or occlusion, or beside a longer ray: llvmpipe runs pixels in batches) may be cut "
                   "short: each sceneSDF call may take up to %s loop passes and llvmpipe ends a pixel's loops after %s "
                   "in all, so such pixels may be wrong; render on a GPU or with --cpu (spec/tolerance.md, \"Renderer "
                   "limits\")\n",
                   ctx->renderer().c_str(), cut, max_steps, shortest_double(out.loop_iterations).c_str(),
                   shortest_double(kLlvmpipeLoopLimit).c_str());
    gl::ImageRenderer gpu(*ctx, out.glsl, out.uniforms);
    if (world)
      for (const auto& u : physics::shader_uniforms(*world, out.uniforms)) gpu.set_uniform_values(u.name, u.values);
    for (const auto& [name, value] : animated)
      for (const auto& u : out.uniforms)
        if (u.name == name) gpu.set_uniform_values(name, {static_cast<float>(value)});
    image = gpu.render(width, height);
    renderer = ctx->renderer();
  }
  errno = 0;
  if (!render::write_png(a.get("--output"), image, width, height)) throw WriteError{shown_path(a.get("--output")), system_reason(errno)};
  if (a.has("--stats")) std::fprintf(stderr, "rendered %dx%d with %s\n", width, height, renderer.c_str());
  return kExitOk;
}

int cmd_simulate(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--stats"}, {"--steps", "--seed", "--impulse-every"});
  if (a.positional.size() != 1) throw UsageError{"simulate takes one scene file"};
  if (!a.has("--steps")) throw UsageError{"simulate needs --steps N"};
  auto steps = static_cast<int>(count_arg(a, "--steps", 0, 0, 10000000));
  std::uint64_t seed = count_arg(a, "--seed", 1, 0, ~0ull >> 1);
  auto every = static_cast<int>(count_arg(a, "--impulse-every", 0, 0, 10000000));
  DiagnosticSink sink(a.positional[0]);
  Scene scene;
  if (!load_scene_file(a.positional[0], sink, scene)) return report(sink);
  auto world = physics::World::create(scene, seed);
  if (!world) {
    std::fprintf(stderr, "sdfc: error: %s has no physics bodies to simulate\n", a.positional[0].c_str());
    return kExitBadInput;
  }
  world->run_steps(steps, every);
  for (const auto& r : world->reports()) std::fprintf(stderr, "physics: %s\n", r.c_str());
  if (a.has("--stats")) print_physics_stats(*world);
  print_out(world->state_json());
  return kExitOk;
}

int cmd_view(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--stats", "--no-panel"}, {"--frames", "--screenshot", "--width", "--height"});
  if (a.positional.size() != 1) throw UsageError{"view takes one scene file"};
  viewer::ViewerOptions o;
  o.scene_path = a.positional[0];
  o.width = static_cast<int>(count_arg(a, "--width", 900, 64, 16384));
  o.height = static_cast<int>(count_arg(a, "--height", 900, 64, 16384));
  o.frames = static_cast<int>(count_arg(a, "--frames", 0, 0, 100000000));
  o.screenshot_path = a.get("--screenshot");
  o.stats = a.has("--stats");
  o.hide_panels = a.has("--no-panel");
  return viewer::run_viewer(o);
}

int cmd_bench(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--quick", "--no-plots"}, {"--out", "--only", "--examples"});
  if (!a.positional.empty()) throw UsageError{"bench takes no scene file (it runs the examples)"};
  bench::BenchOptions o;
  o.quick = a.has("--quick");
  o.plots = !a.has("--no-plots");
  if (a.has("--out")) o.out_dir = a.get("--out");
  o.examples_dir = a.has("--examples") ? a.get("--examples") : SDFC_EXAMPLES_DIR;
  o.command_line = "sdfc";
  for (int i = 1; i < argc; ++i) o.command_line += std::string(" ") + argv[i];
  if (a.has("--only")) {
    std::string list = a.get("--only");
    std::size_t start = 0;
    while (start <= list.size()) {
      std::size_t comma = std::min(list.find(',', start), list.size());
      std::string name = list.substr(start, comma - start);
      if (std::find(bench::kSections.begin(), bench::kSections.end(), name) == bench::kSections.end()) {
        std::string hint = did_you_mean(name, bench::kSections);
        std::string all;
        for (const auto& known : bench::kSections) all += (all.empty() ? "" : ", ") + known;
        throw UsageError{"--only: unknown section '" + name + "' (" + all + ")" +
                         (hint.empty() ? "" : "; did you mean '" + hint + "'?")};
      }
      o.sections.push_back(name);
      start = comma + 1;
    }
  }
  try {
    return bench::run_bench(o, std::cout, std::cerr);
  } catch (const bench::BenchInputError& e) {
    std::fprintf(stderr, "sdfc: error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace sdfc::cli
