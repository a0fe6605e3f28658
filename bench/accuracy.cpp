// Section 2: what accuracy costs in time. Each example scene is rendered with the march settings
// swept one at a time around its defaults (surface epsilon, maximum steps, normal method, step
// scale), plus a small grid of combinations, through the GL shader; and at its defaults by the CPU
// interpreter in float and in double. Every render is held against a reference: the double
// interpreter with a tiny epsilon, many steps and central differences. The errors are the share of
// pixels whose hit/miss differs, the relative depth error and the normal angle where both hit, and
// the colour error; time is the GL frame time (CPU rows: the CPU render time).
#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "driver.h"
#include "image_metrics.h"
#include "render/cpu_renderer.h"
#include "gl/image_renderer.h"
#include "sections.h"

namespace sdfc::bench {

namespace {

enum class Backend { Gl, CpuFloat, CpuDouble };

struct Config {
  std::string name, group;
  Backend backend = Backend::Gl;
  MarchSettings march;
};

const char* backend_name(Backend b) { return b == Backend::Gl ? "gl" : b == Backend::CpuFloat ? "cpu_float" : "cpu_double"; }
const char* normals_name(NormalMethod n) {
  return n == NormalMethod::Forward ? "forward" : n == NormalMethod::Central ? "central" : "tetrahedral";
}

// The scene's shadows: a soft shadow's step cap, or a hard shadow's epsilon, is swept too.
std::vector<Config> sweep(const MarchSettings& d, bool quick, Shadows shadows) {
  const bool soft_shadows = shadows == Shadows::Soft;
  std::vector<Config> c;
  c.push_back({"default", "default", Backend::Gl, d});
  auto add = [&](const std::string& group, const std::string& name, auto edit) {
    MarchSettings m = d;
    edit(m);
    c.push_back({name, group, Backend::Gl, m});
  };
  std::vector<double> eps = quick ? std::vector<double>{1e-2, 2e-3, 1e-4} : std::vector<double>{3e-2, 1e-2, 3e-3, 1e-3, 2e-4, 1e-4, 1e-5};
  for (double e : eps)
    if (e != d.epsilon) add("epsilon", "eps=" + num(e, 2), [&](MarchSettings& m) { m.epsilon = e; });
  std::vector<int> steps = quick ? std::vector<int>{32, 64, 128, 512} : std::vector<int>{16, 32, 64, 96, 128, 192, 512, 1024};
  for (int s : steps)
    if (s != d.max_steps) add("max_steps", "steps=" + std::to_string(s), [&](MarchSettings& m) { m.max_steps = s; });
  for (NormalMethod n : {NormalMethod::Forward, NormalMethod::Central, NormalMethod::Tetrahedral})
    if (n != d.normals) add("normals", std::string("normals=") + normals_name(n), [&](MarchSettings& m) { m.normals = n; });
  std::vector<double> scales = quick ? std::vector<double>{0.7, 1.3} : std::vector<double>{0.5, 0.7, 0.85, 1.15, 1.3, 1.6};
  for (double s : scales) add("step_scale", "scale=" + num(s, 3), [&](MarchSettings& m) { m.step_scale = s; });
  // Over-relaxed sphere tracing with its fallback (march.method "relaxed"), and with a larger epsilon.
  std::vector<double> omegas = quick ? std::vector<double>{1.6} : std::vector<double>{1.2, 1.4, 1.6, 1.8, 2.0};
  for (double w : omegas)
    add("method", "relaxed " + num(w, 3), [&](MarchSettings& m) {
      m.method = MarchMethod::Relaxed;
      m.relaxation = w;
    });
  if (soft_shadows) {
    std::vector<double> caps = quick ? std::vector<double>{2.0} : std::vector<double>{0.5, 1.0, 2.0, 4.0, 1e5};
    for (double cap : caps)
      if (cap != d.shadow_max_step)
        add("shadow_max_step", "shadow step<=" + num(cap, 3), [&](MarchSettings& m) { m.shadow_max_step = cap; });
    if (!quick)
      add("method", "relaxed 1.6 shadow step<=2", [&](MarchSettings& m) {
        m.method = MarchMethod::Relaxed;
        m.relaxation = 1.6;
        m.shadow_max_step = 2.0;
      });
  }
  if (shadows == Shadows::Hard && !quick)
    for (double e : {1e-5, 1e-4, 2e-3})
      add("shadow_epsilon", "shadow eps=" + num(e, 2), [&](MarchSettings& m) { m.shadow_epsilon = e; });
  if (!quick)
    for (double e : {3e-3, 1e-4})
      for (int s : {64, 1024})
        for (double k : {0.85, 1.3})
          add("grid", "eps=" + num(e, 2) + " steps=" + std::to_string(s) + " scale=" + num(k, 3), [&](MarchSettings& m) {
            m.epsilon = e;
            m.max_steps = s;
            m.step_scale = k;
          });
  c.push_back({"cpu float", "precision", Backend::CpuFloat, d});
  c.push_back({"cpu double", "precision", Backend::CpuDouble, d});
  return c;
}

MarchSettings reference_march(const MarchSettings& d) {
  MarchSettings m = d;
  m.epsilon = 1e-6;
  m.epsilon_mode = EpsilonMode::Relative;
  m.max_steps = 20000;
  m.normals = NormalMethod::Central;
  m.normal_step = 1e-5;
  m.step_scale = 1.0;
  m.method = MarchMethod::Sphere;
  // Shadow rays as fine as the format's formulation gets, whatever the defaults are: Quilez's cap of
  // 0.5 per soft step, steps enough to reach the box, and (hard shadows) the reference's epsilon.
  m.shadow_max_step = 0.5;
  m.shadow_steps = 2000;
  m.shadow_epsilon = 0.0;
  return m;
}

GeometryImage from_cpu(const std::vector<render::PixelGeometry>& g, int w, int h) {
  GeometryImage im{w, h, {}, {}, {}};
  for (const auto& px : g) {
    im.t.push_back(px.t);
    im.normal.push_back({px.normal[0], px.normal[1], px.normal[2]});
    im.steps.push_back(px.steps);
  }
  return im;
}

GeometryImage from_gl(const std::vector<float>& rgba, int w, int h) {
  GeometryImage im{w, h, {}, {}, {}};
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    double t = rgba[i + 2];
    im.t.push_back(t >= 0 ? t : -1.0);
    im.normal.push_back(t >= 0 ? decode_octahedral_normal(rgba[i], rgba[i + 1]) : std::array<double, 3>{0, 0, 0});
    im.steps.push_back(rgba[i + 3]);
  }
  return im;
}

struct Result {
  Config config;
  Sample time;
  AccuracyErrors errors;
  double evaluations = 0;  // per pixel, from the CPU twin
  double shadow_evaluations = 0;  // of which on shadow rays
  bool pareto = false;
};

std::string plot_script(const std::string& scene) {
  std::ostringstream s;
  s << "# Accuracy against time for " << scene << " (written by sdfc bench; run gnuplot on it to redraw)\n"
    << "set terminal pngcairo size 1200,560 font ',10' noenhanced\n"
    << "set output 'accuracy_" << scene << ".png'\n"
    << "set datafile separator ','\n"
    << "set multiplot layout 1,2 title 'sdfc bench: " << scene << ", GL frame time against error vs a double-precision reference'\n"
    << "set grid\nset logscale y\nset key top right font ',9'\n"
    << "set xlabel 'frame time, ms (median)'\n";
  auto panel = [&](const std::string& ylabel, int col) {
    s << "set ylabel '" << ylabel << "'\n"
      << "plot for [g in 'default epsilon max_steps normals step_scale method shadow_max_step shadow_epsilon grid'] 'accuracy.csv' every ::1 using "
      << "(strcol(1) eq '" << scene << "' && strcol(4) eq 'gl' && strcol(3) eq g ? $9 : 1/0):(column(" << col
      << ") > 1e-7 ? column(" << col << ") : 1e-7) with points pointsize 1.3 title g, \\\n"
      << "     'accuracy_front_" << scene << ".csv' every ::1 using 2:(column(" << (col == 13 ? 3 : 4) << ") > 1e-7 ? column("
      << (col == 13 ? 3 : 4) << ") : 1e-7) with lines lw 2 lc rgb 'black' title 'Pareto front (colour error)', \\\n"
      << "     'accuracy_front_" << scene << ".csv' every ::1 using 2:(column(" << (col == 13 ? 3 : 4) << ") > 1e-7 ? column("
      << (col == 13 ? 3 : 4) << ") : 1e-7):1 with labels left offset 0.6,0.6 font ',8' notitle\n";
  };
  panel("mean colour error (0-1)", 18);
  panel("hit-mask disagreement (share of pixels)", 13);
  s << "unset multiplot\n";
  return s.str();
}

}  // namespace

SectionReport run_accuracy(const BenchOptions& o, gl::HeadlessContext& ctx, std::ostream& progress) {
  const std::vector<std::string> scenes =
      o.quick ? std::vector<std::string>{"fractal", "bouncy_balls"}
              : std::vector<std::string>{"fractal", "bouncy_balls", "primitives", "repetition", "symmetry"};
  const int size = o.quick ? 128 : 360;
  const int count_size = o.quick ? 48 : 120;  // CPU twin's image for evaluations per pixel
  const int max_runs = o.quick ? 5 : 9;
  const double budget = o.quick ? 0.2 : 1.0;

  CsvWriter csv(o.out_dir + "/accuracy.csv",
                {"scene", "config", "group", "backend", "epsilon", "max_steps", "normals", "step_scale", "time_ms", "time_min_ms",
                 "time_max_ms", "time_vs_default", "mask_mismatch", "depth_median", "depth_p95", "normal_mean_deg", "normal_p95_deg",
                 "color_mean", "color_far", "steps_per_pixel", "evaluations_per_pixel", "pareto", "method", "relaxation",
                 "shadow_max_step", "shadow_evaluations_per_pixel"});
  std::ostringstream md;
  SectionReport report;
  md << "Each scene at " << size << "x" << size << " against a reference rendered by the double interpreter (epsilon 1e-6 relative, "
     << "20000 steps, central differences with step 1e-5). time vs default: GL rows over the GL default's time, CPU rows "
     << "over the CPU float render's. mask: share of pixels whose hit differs; depth: median |t - t_ref| / t_ref; normal: 95th percentile "
     << "angle, degrees; colour: mean channel error (0-1) and share of pixels more than 8 levels off. Evaluations per pixel "
     << "from the CPU twin at " << count_size << "x" << count_size << ". ★: on the Pareto front of GL time against colour error.\n\n";
  std::size_t total = 0;
  auto configs = [&](const Scene& s) { return sweep(s.render_settings.march, o.quick, s.render_settings.shadows); };
  for (const auto& name : scenes) total += configs(load_example(o, name)).size();
  Progress p(progress, "accuracy", static_cast<int>(total + 2 * scenes.size()));

  for (const auto& name : scenes) {
    Scene scene = load_example(o, name);
    const RenderSettings base = scene.render_settings;
    CompileOptions co;
    co.full_shader = true;
    CompileOutput compiled = compile_scene(scene, co, name + ".json");

    p.step(name + ": double-precision reference");
    RenderSettings ref_settings = base;
    ref_settings.march = reference_march(base.march);
    std::vector<render::PixelGeometry> ref_geometry;
    render::CpuRenderOptions ref_options;
    ref_options.precision = render::Precision::Double;
    ref_options.geometry = &ref_geometry;
    auto t0 = std::chrono::steady_clock::now();
    std::vector<unsigned char> ref_rgba = render::render_cpu(compiled.module, ref_settings, RenderMode::Shaded, size, size, ref_options);
    double ref_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    GeometryImage ref = from_cpu(ref_geometry, size, size);
    p.done(num(ref_seconds, 3) + " s");

    // The GL configurations' shaders stay alive for a second timing round: a shared machine has
    // slow spells that last seconds, and the lower of two medians taken minutes apart is the
    // honest one. Before the first, the default shader warms the driver up (shader caches,
    // llvmpipe's threads) for a while, untimed.
    std::vector<Result> results;
    std::vector<std::unique_ptr<gl::ImageRenderer>> timed;  // per result; null for CPU rows
    {
      gl::ImageRenderer warm(ctx, compiled.glsl, compiled.uniforms);
      time_repeated([&] { warm.draw_and_finish(size, size); }, 0, 3, 100, 0.5);
    }
    for (const Config& c : configs(scene)) {
      p.step(name + ": " + c.name + " (" + backend_name(c.backend) + ")");
      Scene variant = scene;
      variant.render_settings.march = c.march;
      Result r{c, {}, {}, 0, 0, false};
      std::vector<unsigned char> rgba;
      GeometryImage geometry;
      if (c.backend == Backend::Gl) {
        CompileOutput shaded = compile_scene(variant, co, name + ".json");
        CompileOptions go = co;
        go.mode = RenderMode::Geometry;
        CompileOutput geo = compile_scene(variant, go, name + ".json");
        auto shaded_renderer = std::make_unique<gl::ImageRenderer>(ctx, shaded.glsl, shaded.uniforms);
        gl::ImageRenderer geometry_renderer(ctx, geo.glsl, geo.uniforms);
        r.time = time_repeated([&] { shaded_renderer->draw_and_finish(size, size); }, 1, 3, max_runs, budget);
        rgba = shaded_renderer->render(size, size);
        geometry = from_gl(geometry_renderer.render_float(size, size), size, size);
        timed.push_back(std::move(shaded_renderer));
      } else {
        timed.push_back(nullptr);
        std::vector<render::PixelGeometry> g;
        render::CpuRenderOptions options;
        options.precision = c.backend == Backend::CpuDouble ? render::Precision::Double : render::Precision::Float;
        options.geometry = &g;
        r.time = time_repeated([&] { rgba = render::render_cpu(compiled.module, variant.render_settings, RenderMode::Shaded, size, size, options); },
                               0, 1, o.quick ? 1 : 3, budget);
        geometry = from_cpu(g, size, size);
      }
      r.errors = compare_to_reference(ref, geometry, ref_rgba, rgba);
      render::CpuRenderStats stats;
      render::render_cpu(compiled.module, variant.render_settings, RenderMode::Shaded, count_size, count_size, &stats);
      r.evaluations = stats.evaluations / (double(count_size) * count_size);
      r.shadow_evaluations = stats.shadow_evaluations / (double(count_size) * count_size);
      results.push_back(r);
      p.done(num(r.time.median * 1e3, 3) + " ms, colour error " + num(r.errors.color_mean, 3) + ", mask " +
             num(r.errors.mask_mismatch * 100, 3) + "%");
    }

    p.step(name + ": second timing round of the GL configurations");
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (!timed[i]) continue;
      Sample again = time_repeated([&] { timed[i]->draw_and_finish(size, size); }, 1, 3, max_runs, budget);
      if (again.median < results[i].time.median) results[i].time = again;
    }
    timed.clear();
    p.done("done");

    std::vector<std::pair<double, double>> points;
    std::vector<std::size_t> gl_rows;
    for (std::size_t i = 0; i < results.size(); ++i)
      if (results[i].config.backend == Backend::Gl) {
        points.emplace_back(results[i].time.median, results[i].errors.color_mean);
        gl_rows.push_back(i);
      }
    std::vector<bool> front = pareto_front(points);
    for (std::size_t k = 0; k < gl_rows.size(); ++k) results[gl_rows[k]].pareto = front[k];

    double gl_default = results.front().time.median, cpu_default = 0;
    for (const Result& r : results)
      if (r.config.backend == Backend::CpuFloat) cpu_default = r.time.median;
    md << "#### " << name << "\n\nReference: " << num(ref_seconds, 3) << " s on the CPU, " << num(summarize(ref.steps).median, 4)
       << " median steps per pixel.\n\n"
       << "| configuration | backend | ms | time vs default | mask | depth | normal p95 | colour | far pixels | steps/px | evals/px | shadow evals/px |\n"
       << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    std::vector<const Result*> front_rows;
    for (const Result& r : results) {
      double vs = r.time.median / (r.config.backend == Backend::Gl ? gl_default : cpu_default);
      const MarchSettings& m = r.config.march;
      const AccuracyErrors& e = r.errors;
      csv.row({name, r.config.name, r.config.group, backend_name(r.config.backend), num(m.epsilon), std::to_string(m.max_steps),
               normals_name(m.normals), num(m.step_scale), num(r.time.median * 1e3), num(r.time.min * 1e3), num(r.time.max * 1e3),
               num(vs, 4), num(e.mask_mismatch), num(e.depth_median), num(e.depth_p95), num(e.normal_mean_deg), num(e.normal_p95_deg),
               num(e.color_mean), num(e.color_far), num(e.steps_mean), num(r.evaluations), r.config.backend == Backend::Gl ? (r.pareto ? "1" : "0") : "",
               m.method == MarchMethod::Relaxed ? "relaxed" : "sphere", num(m.relaxation), num(m.shadow_max_step), num(r.shadow_evaluations)});
      md << "| " << r.config.name << (r.pareto ? " ★" : "") << " | " << backend_name(r.config.backend) << " | "
         << num(r.time.median * 1e3, 3) << " | " << num(vs, 3) << "x | " << num(e.mask_mismatch * 100, 2) << "% | "
         << num(e.depth_median, 2) << " | " << num(e.normal_p95_deg, 3) << "° | " << num(e.color_mean, 2) << " | "
         << num(e.color_far * 100, 2) << "% | " << num(e.steps_mean, 3) << " | " << num(r.evaluations, 3) << " | "
         << num(r.shadow_evaluations, 3) << " |\n";
      if (r.pareto) front_rows.push_back(&r);
    }
    md << "\n";
    std::sort(front_rows.begin(), front_rows.end(), [](const Result* a, const Result* b) { return a->time.median < b->time.median; });
    CsvWriter front_csv(o.out_dir + "/accuracy_front_" + name + ".csv", {"config", "time_ms", "mask_mismatch", "color_mean"});
    for (const Result* r : front_rows)
      front_csv.row({r->config.name, num(r->time.median * 1e3), num(r->errors.mask_mismatch), num(r->errors.color_mean)});
    std::string gp = o.out_dir + "/accuracy_" + name + ".gp";
    write_text_file(gp, plot_script(name));
    report.gnuplot_scripts.push_back(gp);
  }
  report.markdown = md.str();
  return report;
}

}  // namespace sdfc::bench
