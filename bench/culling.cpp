// Section 5: what bounds culling buys (issue 10). Two scenes, each culled and unculled in the same
// run (CompileOptions::cull and ::tables, RenderSettings::cull, Evaluator's cull flag):
//
// - the generated city of scripts/gen-city.py (bench/city_scene.cpp builds the same JSON) at 10 to
//   10,000 objects, culled with union tables, culled with every child written out, and unculled:
//   sdfc's compile time, the driver's program link and first frame (llvmpipe compiles
//   the shader's code for the draw there), the whole render (`sdfc render`'s work: compile, link,
//   one frame read back), the frame time (culled and unculled frames interleaved), steps and
//   sceneSDF evaluations per pixel from the CPU twin, and the interpreter's points per second;
// - the bouncy balls at 1 to 1024 (instances over a vec3_array uniform): frame time culled,
//   unculled and the hand-written seed-style shader, interleaved.
//
// Every ratio is against a row of the same run: the 10-object city, the unculled variant, the
// hand-written shader at 40 balls.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "city_scene.h"
#include "driver.h"
#include "eval/eval.h"
#include "image_metrics.h"
#include "passes/culling.h"
#include "passes/pass.h"
#include "physics/shader_state.h"
#include "physics/world.h"
#include "render/cpu_renderer.h"
#include "gl/image_renderer.h"
#include "gl/shader_check.h"
#include "sections.h"
#include "seed_shaders.h"

namespace sdfc::bench {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr int kMaxBalls = 1024;  // the validator's kMaxArrayLength

struct CityVariant {
  bool measured = false;  // compiled by sdfc (always), and drawn on GL when `gl`
  bool gl = false;
  bool counted = false;   // steps and evaluations from the CPU twin
  std::size_t ir_nodes = 0, glsl_bytes = 0, box_tests = 0;
  double compile_s = 0, link_s = 0, first_frame_s = 0;
  Sample frame;
  double steps = 0, evaluations = 0;
  Sample interp;  // seconds for the point set
  std::vector<unsigned char> image;
};

// The city's variants, in the order of CityRow::v.
constexpr int kCityVariants = 3;
const char* const kCityVariantNames[kCityVariants] = {"tables", "written out", "unculled"};
constexpr int kTables = 0, kWritten = 1, kUnculled = 2;

struct CityRow {
  int count = 0;
  CityVariant v[kCityVariants];
  double difference = -1;  // share of pixels more than 16 levels apart, tables vs unculled; -1: not drawn both
};

struct BallRow {
  int count = 0;
  Sample culled, unculled, seed;
  double steps = 0, evaluations = 0, diff_seed = 0, diff_unculled = 0;
  // On llvmpipe, the unculled and hand-written shaders loop over every ball in every sceneSDF call,
  // and a pixel's loops end after so many calls (gl/shader_check.h; 0: no limit): the share of the
  // CPU twin's pixels that make more calls (march, normals) is cut short there.
  int cut_after_calls = 0;
  double cut_share = 0;
};

Scene city_scene(int count) {
  DiagnosticSink sink("city.json");
  Scene scene;
  if (!load_scene_text(city_scene_json(count, 1), sink, scene))
    throw std::logic_error("internal error: the generated city of " + std::to_string(count) + " objects does not validate:\n" +
                           sink.format_all());
  scene.file = "city-" + std::to_string(count) + ".json";
  return scene;
}

// Points spread over the city's volume (its grid's width plus a margin, up to above the tallest
// building), the same normalized set scaled to each city.
std::vector<cpu::V3<float>> city_points(int count, std::size_t n) {
  double side = std::ceil(std::sqrt(static_cast<double>(count)));
  double half = side * 2.0 + 4.0;
  std::vector<cpu::V3<float>> pts(n);
  std::uint64_t s = 777;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 40) * (1.0 / 16777216.0);
  };
  for (auto& p : pts) {
    double x = (2 * u() - 1) * half, y = -1.0 + 15.0 * u(), z = (2 * u() - 1) * half;
    p = {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
  }
  return pts;
}

std::string ms(double seconds, int digits = 4) { return num(seconds * 1e3, digits); }
std::string ratio(double a, double b) { return b > 0 && a > 0 ? num(a / b, 4) : "nan"; }
std::string x_ratio(double a, double b) { return b > 0 && a > 0 ? num(a / b, 3) + "x" : "–"; }

std::string city_gnuplot(const std::string& csv, const std::string& png) {
  std::ostringstream s;
  s << "# Culling on the generated city (written by sdfc bench; run gnuplot on it to redraw)\n"
    << "set terminal pngcairo size 1600,520 font ',11' noenhanced\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set key top left\nset grid\nset logscale xy\nset xlabel 'objects'\n"
    << "set multiplot layout 1,3 title 'sdfc bench: the generated city (scripts/gen-city.py), culled vs unculled'\n";
  struct Panel {
    const char* title;
    const char* ylabel;
    int col, lo, hi;  // columns (1-based); lo/hi 0: no error bars
  };
  // Columns: see the CSV header in run_culling.
  for (const Panel& p : {Panel{"frame time", "ms (median; bars: min to max)", 10, 11, 12},
                         Panel{"whole render: compile + link + first frame", "ms", 9, 0, 0},
                         Panel{"interpreter", "Mpoints/s", 20, 0, 0}}) {
    s << "set title '" << p.title << "'\nset ylabel '" << p.ylabel << "'\nplot ";
    bool first = true;
    for (const char* variant : kCityVariantNames) {
      if (!first) s << ", \\\n     ";
      first = false;
      s << "'" << csv << "' every ::1 using (strcol(2) eq '" << variant << "' ? $1 : 1/0):" << p.col;
      if (p.lo) s << ":" << p.lo << ":" << p.hi << " with yerrorlines";
      else s << " with linespoints";
      s << " lw 2 title '" << variant << "'";
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

std::string balls_gnuplot(const std::string& csv, const std::string& png, int size) {
  std::ostringstream s;
  s << "# Frame time against ball count, culled / unculled / hand-written (written by sdfc bench)\n"
    << "set terminal pngcairo size 900,560 font ',11' noenhanced\n"
    << "set output '" << png << "'\n"
    << "set datafile separator ','\n"
    << "set key top left\nset grid\nset logscale xy\n"
    << "set xlabel 'balls'\nset ylabel 'frame time, ms (median; bars: min to max)'\n"
    << "set title 'sdfc bench: bouncy balls at " << size << "x" << size << ", culled vs unculled vs hand-written seed-style'\n"
    << "plot '" << csv << "' every ::1 using 1:2:3:4 with yerrorlines lw 2 title 'generated, culled', \\\n"
    << "     '" << csv << "' every ::1 using 1:5:6:7 with yerrorlines lw 2 title 'generated, unculled', \\\n"
    << "     '" << csv << "' every ::1 using 1:8:9:10 with yerrorlines lw 2 title 'hand-written'\n";
  return s.str();
}

}  // namespace

SectionReport run_culling(const BenchOptions& o, gl::HeadlessContext& ctx, std::ostream& progress) {
  const std::vector<int> city_counts = o.quick ? std::vector<int>{10, 40} : std::vector<int>{10, 100, 1000, 10000};
  // Objects up to which a variant is drawn on GL. On llvmpipe the driver's compile of the
  // 1,000-object city written out did not finish in minutes (culled: still compiling after 11.5
  // minutes of CPU; unculled: after 6.5; docs/benchmarks.md), so those variants are drawn up to 100
  // objects; beyond, they are compiled by sdfc, counted by the CPU twin and interpreted only. With
  // tables, whose data is a texture, the code and its compile stay nearly flat: drawn at every size.
  const int gl_max[kCityVariants] = {kCityMaxCount, 100, 100};
  const int count_max_unculled = 1000;  // the CPU twin's unculled render beyond this is minutes
  const int size = o.quick ? 96 : 300;
  const int count_size = o.quick ? 32 : 64;  // the CPU twin's image for steps and evaluations
  const std::size_t interp_points = o.quick ? 4000 : 40000;
  const std::vector<int> ball_counts = o.quick ? std::vector<int>{1, 40, 256}
                                               : std::vector<int>{1, 4, 16, 40, 64, 128, 256, 512, 1024};
  const int ball_size = o.quick ? 96 : 300;
  const int min_runs = 3, max_runs = o.quick ? 3 : 9;
  const double budget = o.quick ? 0.3 : 3.0;
  const std::string nonce = std::to_string(Clock::now().time_since_epoch().count());

  Progress p(progress, "culling", static_cast<int>(city_counts.size() + ball_counts.size()));

  // --- the city ---
  std::vector<CityRow> city;
  for (int count : city_counts) {
    p.step("city of " + std::to_string(count));
    Scene scene = city_scene(count);
    CityRow row;
    row.count = count;
    std::unique_ptr<gl::ImageRenderer> renderers[kCityVariants];
    for (int k = 0; k < kCityVariants; ++k) {
      bool cull = k != kUnculled;
      CityVariant& v = row.v[k];
      CompileOptions co;
      co.full_shader = true;
      co.cull = cull;
      co.tables = k == kTables;
      auto t = Clock::now();
      CompileOutput out = compile_scene(scene, co, scene.file);
      v.compile_s = since(t);
      v.measured = true;
      v.ir_nodes = out.module.size();
      v.glsl_bytes = out.glsl.size();
      if (cull) {
        CullPlan plan = plan_culling(out.module, co.tables);
        for (const auto& u : plan.unions) v.box_tests += u.groups.size();
      }
      if (count <= gl_max[k]) {
        // A comment unique to this run keeps a driver's shader cache (Mesa's disk cache) from
        // answering the link: every link here compiles.
        std::string glsl = out.glsl + "\n// sdfc bench " + nonce + " " + kCityVariantNames[k] + "\n";
        t = Clock::now();
        renderers[k] = std::make_unique<gl::ImageRenderer>(ctx, glsl, out.uniforms);
        v.link_s = since(t);
        t = Clock::now();
        v.image = renderers[k]->render(size, size);
        v.first_frame_s = since(t);
        v.gl = true;
      }
      // The CPU twin and the interpreter do not depend on how the shader writes a union out.
      if (k == kWritten) continue;
      if (cull || count <= count_max_unculled) {
        RenderSettings rs = scene.render_settings;
        rs.cull = cull;
        render::CpuRenderStats stats;
        render::render_cpu(out.module, rs, RenderMode::Shaded, count_size, count_size, &stats);
        v.steps = stats.mean_steps;
        v.evaluations = stats.evaluations / (double(count_size) * count_size);
        v.counted = true;
      }
      std::vector<cpu::V3<float>> pts = city_points(count, interp_points);
      std::vector<float> d(pts.size());
      Evaluator<float> e(out.module, {}, cull);
      v.interp = time_repeated([&] { e.distances_parallel(pts.data(), pts.size(), d.data()); }, 1, min_runs, max_runs, budget / 3);
    }
    std::vector<std::function<void()>> draws;
    std::vector<int> drawn;
    for (int k = 0; k < kCityVariants; ++k)
      if (renderers[k]) {
        draws.push_back([&, k] { renderers[k]->draw_and_finish(size, size); });
        drawn.push_back(k);
      }
    if (!draws.empty()) {
      std::vector<Sample> t = time_interleaved_all(draws, 1, min_runs, max_runs, budget);
      for (std::size_t i = 0; i < drawn.size(); ++i) row.v[drawn[i]].frame = t[i];
    }
    const CityVariant &tab = row.v[kTables], &unc = row.v[kUnculled];
    if (tab.gl && unc.gl) row.difference = far_pixel_share(tab.image, unc.image, 16);
    for (auto& v : row.v) v.image.clear();
    city.push_back(row);
    p.done(tab.gl ? ms(tab.frame.median, 3) + " ms with tables vs " +
                        (unc.gl ? ms(unc.frame.median, 3) + " ms unculled" : std::string("no unculled frame")) + ", link " +
                        num(tab.link_s, 3) + " s vs " + num(unc.link_s, 3) + " s"
                  : "compiled and interpreted only");
  }

  // --- the balls ---
  Scene balls = load_example(o, "bouncy_balls", [](nlohmann::json& doc) { doc["params"]["balls"]["max_count"] = kMaxBalls; });
  const Param& size_param = balls_param(balls, "visible_size");
  const Param& blend_param = balls_param(balls, "blending");
  std::unique_ptr<gl::ImageRenderer> gen[2];
  std::vector<UniformInfo> gen_uniforms[2];
  Module balls_module;
  for (int k = 0; k < 2; ++k) {
    CompileOptions co;
    co.full_shader = true;
    co.cull = k == 0;
    CompileOutput out = compile_scene(balls, co, "bouncy_balls.json");
    gen[k] = std::make_unique<gl::ImageRenderer>(ctx, out.glsl, out.uniforms);
    gen_uniforms[k] = out.uniforms;
    if (k == 0) balls_module = out.module;
  }
  BaselineShader seed_src =
      seed_balls_shader(balls.render_settings, kMaxBalls, march_step_factor(balls.render_settings.march, scene_lipschitz(balls_module)));
  gl::ImageRenderer seed(ctx, seed_src.fragment, seed_src.uniforms);
  seed.set_uniform_values("visibleSize", {static_cast<float>(size_param.default_value.at(0))});
  seed.set_uniform_values("blending", {static_cast<float>(blend_param.default_value.at(0))});
  std::vector<BallRow> ball_rows;
  for (int n : ball_counts) {
    p.step(std::to_string(n) + " balls");
    // The example's 6-unit box, made taller for more than 40 balls so that they start as densely as
    // its 40 do; after one simulated second they fall into a pile with a rain of balls above it.
    Scene world_scene = load_example(o, "bouncy_balls", [&](nlohmann::json& doc) {
      doc["params"]["balls"]["max_count"] = kMaxBalls;
      doc["physics"]["box"]["max"][1] = 6.0 * std::max(1.0, n / 40.0);
    });
    auto world = physics::World::create(world_scene, 1);
    if (!world) throw BenchInputError(balls.file + " has no physics balls (the bench needs the bouncy balls example)");
    world->set_ball_count(n);
    world->run_steps(120, 0);
    // The culling shader also reads the group boxes of the active positions (driver.h,
    // instance_groups_for): the uniforms `sdfc render` and the viewer set, from the same function.
    for (int k = 0; k < 2; ++k)
      for (const auto& u : physics::shader_uniforms(*world, gen_uniforms[k])) {
        gen[k]->set_uniform_values(u.name, u.values);
        if (k == 0 && u.name == param_uniform_name("balls")) seed.set_uniform_values("ballPos", u.values);  // kMaxBalls of them too
      }
    seed.set_uniform_values("ballCount", {static_cast<float>(n)});
    BallRow row;
    row.count = n;
    std::vector<unsigned char> a = gen[0]->render(ball_size, ball_size);
    row.diff_unculled = far_pixel_share(a, gen[1]->render(ball_size, ball_size), 16);
    row.diff_seed = far_pixel_share(a, seed.render(ball_size, ball_size), 16);
    std::vector<Sample> t = time_interleaved_all({[&] { gen[0]->draw_and_finish(ball_size, ball_size); },
                                                  [&] { gen[1]->draw_and_finish(ball_size, ball_size); },
                                                  [&] { seed.draw_and_finish(ball_size, ball_size); }},
                                                 1, min_runs, max_runs, budget);
    row.culled = t[0];
    row.unculled = t[1];
    row.seed = t[2];
    render::CpuRenderStats stats;
    render::CpuRenderOptions cpu_options;
    cpu_options.param_overrides = physics::param_overrides(*world, balls.params.size());
    std::vector<render::PixelGeometry> geometry;
    cpu_options.geometry = &geometry;
    render::render_cpu(balls_module, balls.render_settings, RenderMode::Shaded, count_size, count_size, cpu_options, &stats);
    // n passes of the loop over the balls and its failing test, in every call.
    const double calls = gl::sdf_calls_before_cut(ctx, n + 1.0);
    if (std::isfinite(calls)) {
      row.cut_after_calls = static_cast<int>(calls);
      std::size_t cut = 0;
      for (const render::PixelGeometry& g : geometry) cut += g.evaluations > calls;
      row.cut_share = static_cast<double>(cut) / static_cast<double>(geometry.size());
    }
    row.steps = stats.mean_steps;
    row.evaluations = stats.evaluations / (double(count_size) * count_size);
    ball_rows.push_back(row);
    p.done(ms(row.culled.median, 3) + " ms culled, " + ms(row.unculled.median, 3) + " ms unculled, " + ms(row.seed.median, 3) +
           " ms hand-written");
    if (row.diff_seed > 0.02)
      progress << "culling: warning: the hand-written balls image at " << n << " differs from the generated one on "
               << num(row.diff_seed * 100, 3) << "% of pixels\n";
  }

  // --- CSV ---
  const CityRow& base = city.front();  // the 10-object city
  CsvWriter csv(o.out_dir + "/culling_city.csv",
                {"objects", "variant", "ir_nodes", "glsl_bytes", "box_tests", "compile_ms", "link_ms", "first_frame_ms",
                 "whole_render_ms", "frame_ms", "frame_min_ms", "frame_max_ms", "runs", "frame_vs_10", "whole_render_vs_10",
                 "unculled_over_tables_frame", "steps_per_pixel", "evaluations_per_pixel", "ns_per_evaluation",
                 "interp_mpoints_per_s", "interp_vs_10", "image_difference"});
  auto whole = [](const CityVariant& v) { return v.gl ? v.compile_s + v.link_s + v.first_frame_s : 0.0; };
  auto mps = [&](const CityVariant& v) { return v.interp.median > 0 ? static_cast<double>(interp_points) / v.interp.median / 1e6 : 0.0; };
  auto ns_eval = [&](const CityVariant& v) {
    return v.gl && v.counted && v.evaluations > 0 ? v.frame.median / (v.evaluations * size * size) * 1e9 : 0.0;
  };
  // Variant by variant, so that each curve's rows are contiguous and gnuplot draws them as one line.
  for (int k = 0; k < kCityVariants; ++k)
    for (const CityRow& r : city) {
      const CityVariant& v = r.v[k];
      const CityVariant& b = base.v[k];
      auto opt = [](bool has, const std::string& s) { return has ? s : std::string("nan"); };
      csv.row({std::to_string(r.count), kCityVariantNames[k], std::to_string(v.ir_nodes), std::to_string(v.glsl_bytes),
               std::to_string(v.box_tests), ms(v.compile_s, 6), opt(v.gl, ms(v.link_s, 6)), opt(v.gl, ms(v.first_frame_s, 6)),
               opt(v.gl, ms(whole(v), 6)), opt(v.gl, ms(v.frame.median, 6)), opt(v.gl, ms(v.frame.min, 6)),
               opt(v.gl, ms(v.frame.max, 6)), std::to_string(v.frame.runs), opt(v.gl, ratio(v.frame.median, b.frame.median)),
               opt(v.gl, ratio(whole(v), whole(b))),
               opt(r.v[kTables].gl && r.v[kUnculled].gl, ratio(r.v[kUnculled].frame.median, r.v[kTables].frame.median)),
               opt(v.counted, num(v.steps, 4)), opt(v.counted, num(v.evaluations, 4)), opt(ns_eval(v) > 0, num(ns_eval(v), 4)),
               opt(mps(v) > 0, num(mps(v), 4)), opt(mps(v) > 0, ratio(b.interp.median, v.interp.median)),
               opt(r.difference >= 0, num(r.difference, 3))});
    }
  CsvWriter bcsv(o.out_dir + "/culling_balls.csv",
                 {"balls", "culled_ms", "culled_min_ms", "culled_max_ms", "unculled_ms", "unculled_min_ms", "unculled_max_ms",
                  "handwritten_ms", "handwritten_min_ms", "handwritten_max_ms", "runs", "unculled_over_culled",
                  "handwritten_over_culled", "steps_per_pixel", "evaluations_per_pixel", "ns_per_evaluation",
                  "difference_vs_handwritten", "difference_vs_unculled", "llvmpipe_cut_after_calls",
                  "llvmpipe_cut_pixels"});
  for (const BallRow& r : ball_rows) {
    double ns = r.evaluations > 0 ? r.culled.median / (r.evaluations * ball_size * ball_size) * 1e9 : 0;
    bcsv.row({std::to_string(r.count), ms(r.culled.median, 6), ms(r.culled.min, 6), ms(r.culled.max, 6), ms(r.unculled.median, 6),
              ms(r.unculled.min, 6), ms(r.unculled.max, 6), ms(r.seed.median, 6), ms(r.seed.min, 6), ms(r.seed.max, 6),
              std::to_string(r.culled.runs), ratio(r.unculled.median, r.culled.median), ratio(r.seed.median, r.culled.median),
              num(r.steps, 4), num(r.evaluations, 4), num(ns, 4), num(r.diff_seed, 3), num(r.diff_unculled, 3),
              std::to_string(r.cut_after_calls), num(r.cut_share, 3)});
  }

  // --- summary ---
  std::ostringstream md;
  md << "**The generated city** (`scripts/gen-city.py --seed 1`, built in memory by bench/city_scene.cpp) at " << size << "x"
     << size << ". Compile: sdfc's own (read to GLSL, glslang included); link: the driver's program creation; first frame: "
     << "the first draw read back (llvmpipe compiles the shader's code for the draw there); whole render = the three, what "
     << "`sdfc render` does before writing the PNG. Frames: medians (min to max) of culled and unculled frames timed "
     << "alternately. Steps and evaluations per pixel from the CPU twin at " << count_size << "x" << count_size
     << "; ns/eval = frame time / (evaluations per pixel x pixels). Interpreter: " << interp_points
     << " points over the city's volume, `Evaluator<float>::distances_parallel`. Ratios \"vs 10\" are against the 10-object "
     << "city of the same variant; \"differs\": pixels more than 16 levels apart between the images with tables and unculled. "
     << "Variants: tables (culled, children of one shape as data: the default), written out (culled, `--no-tables`: one "
     << "block of code per child), unculled (`--no-cull`); the interpreter and the CPU twin do not depend on how the "
     << "shader writes the union, so they are measured culled and unculled only.\n\n"
     << "| objects | variant | GLSL KB | box tests | compile ms | link ms | first frame ms | whole render ms | whole vs 10 | frame ms | "
        "frame vs 10 | unculled / tables | steps/px | evals/px | ns/eval | interp Mpts/s | differs |\n"
     << "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const CityRow& r : city)
    for (int k = 0; k < kCityVariants; ++k) {
      const CityVariant& v = r.v[k];
      const CityVariant& b = base.v[k];
      md << "| " << r.count << " | " << kCityVariantNames[k] << " | " << num(static_cast<double>(v.glsl_bytes) / 1024.0, 3) << " | "
         << (k != kUnculled ? std::to_string(v.box_tests) : "–") << " | " << ms(v.compile_s) << " | " << (v.gl ? ms(v.link_s) : "–")
         << " | " << (v.gl ? ms(v.first_frame_s) : "–") << " | " << (v.gl ? ms(whole(v)) : "–") << " | "
         << (v.gl ? x_ratio(whole(v), whole(b)) : "–") << " | "
         << (v.gl ? ms(v.frame.median) + " (" + ms(v.frame.min, 3) + "–" + ms(v.frame.max, 3) + ")" : "not drawn") << " | "
         << (v.gl ? x_ratio(v.frame.median, b.frame.median) : "–") << " | "
         << (k == kTables && r.v[kTables].gl && r.v[kUnculled].gl ? x_ratio(r.v[kUnculled].frame.median, r.v[kTables].frame.median) : "")
         << " | " << (v.counted ? num(v.steps, 3) : "–") << " | " << (v.counted ? num(v.evaluations, 3) : "–") << " | "
         << (ns_eval(v) > 0 ? num(ns_eval(v), 3) : "–") << " | " << (mps(v) > 0 ? num(mps(v), 3) : "–") << " | "
         << (k == kTables && r.difference >= 0 ? num(r.difference * 100, 2) + "%" : "") << " |\n";
    }
  md << "\n";
  for (const CityRow& r : city) {
    if (r.count == base.count) continue;
    const CityVariant& c = r.v[kTables];
    const CityVariant& u = r.v[kUnculled];
    md << "- city " << r.count << ", culled with tables: ";
    if (c.gl)
      md << "frame " << x_ratio(c.frame.median, base.v[kTables].frame.median) << " the 10-object city's (target at most 10x), whole render "
         << x_ratio(whole(c), whole(base.v[kTables])) << " (target at most 10x), link " << x_ratio(c.link_s, base.v[kTables].link_s)
         << "; ";
    else
      md << "not drawn on GL; ";
    md << "interpreter " << num(mps(c), 3) << " Mpoints/s, " << x_ratio(c.interp.median > 0 ? u.interp.median : 0, c.interp.median)
       << " the unculled interpreter's speed";
    if (r.v[kWritten].gl && c.gl)
      md << "; written out: link " << x_ratio(r.v[kWritten].link_s, c.link_s) << " and frame "
         << x_ratio(r.v[kWritten].frame.median, c.frame.median) << " the tables'";
    if (u.gl && c.gl)
      md << "; unculled frame " << x_ratio(u.frame.median, base.v[kUnculled].frame.median) << " its 10-object city's, whole render "
         << x_ratio(whole(u), whole(base.v[kUnculled]));
    md << ".\n";
  }
  md << "\n**Bouncy balls** (`examples/bouncy_balls.json`, `max_count` raised to " << kMaxBalls << "; positions from Bullet after one "
     << "simulated second, seed 1, in the example's box made taller beyond 40 balls) at " << ball_size << "x" << ball_size
     << ": frame time of the generated shader culled and unculled and of the hand-written seed-style shader, timed in turn. "
     << "Steps and evaluations per pixel from the CPU twin at " << count_size << "x" << count_size
     << " (the same rays for both variants).\n\n"
     << "| balls | culled ms | unculled ms | hand-written ms | unculled / culled | hand-written / culled | steps/px | evals/px | "
        "ns/eval | differs vs hand-written |\n"
     << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const BallRow* b40 = nullptr;
  const BallRow* b256 = nullptr;
  const BallRow* b1024 = nullptr;
  for (const BallRow& r : ball_rows) {
    if (r.count == 40) b40 = &r;
    if (r.count == 256) b256 = &r;
    if (r.count == 1024) b1024 = &r;
    double ns = r.evaluations > 0 ? r.culled.median / (r.evaluations * ball_size * ball_size) * 1e9 : 0;
    md << "| " << r.count << (r.cut_share > 0 ? " ‡" : "") << " | " << ms(r.culled.median) << " (" << ms(r.culled.min, 3) << "–" << ms(r.culled.max, 3) << ") | "
       << ms(r.unculled.median) << " | " << ms(r.seed.median) << " | " << x_ratio(r.unculled.median, r.culled.median) << " | "
       << x_ratio(r.seed.median, r.culled.median) << " | " << num(r.steps, 3) << " | " << num(r.evaluations, 3) << " | "
       << num(ns, 3) << " | " << num(r.diff_seed * 100, 2) << "% |\n";
  }
  md << "\n";
  std::string cut_rows;
  for (const BallRow& r : ball_rows)
    if (r.cut_share > 0)
      cut_rows += std::string(cut_rows.empty() ? "" : "; ") + "at " + std::to_string(r.count) + " balls " +
                  num(r.cut_share * 100, 2) + "% of the pixels make more than " + std::to_string(r.cut_after_calls) + " calls";
  if (!cut_rows.empty())
    md << "‡ " << ctx.renderer() << " ends a pixel's loops after " << num(kLlvmpipeLoopLimit, 6)
       << " passes in all (spec/tolerance.md, \"Renderer limits\"), and the unculled and hand-written shaders loop "
          "over every ball in every sceneSDF call, so a pixel that makes too many calls is cut short in those two: "
       << cut_rows
       << " (the CPU twin's count at " << count_size << "x" << count_size << ", march and normals). Their frames there are faster, and their images differ, for "
          "that reason (on at least those pixels: llvmpipe runs pixels in batches that share the count).\n\n";
  if (b40 && b256)
    md << "- 256 balls culled: " << ms(b256->culled.median, 4) << " ms, " << x_ratio(b256->culled.median, b40->seed.median)
       << " the hand-written shader's 40 balls (" << ms(b40->seed.median, 4) << " ms; target at most 1x).\n";
  if (b256 && b1024)
    md << "- 1024 balls culled: " << x_ratio(b1024->culled.median, b256->culled.median) << " the 256-ball frame (target at most 2x).\n";
  md << "\n";

  SectionReport report;
  report.markdown = md.str();
  std::string gp = o.out_dir + "/culling_city.gp";
  write_text_file(gp, city_gnuplot("culling_city.csv", "culling_city.png"));
  report.gnuplot_scripts.push_back(gp);
  gp = o.out_dir + "/culling_balls.gp";
  write_text_file(gp, balls_gnuplot("culling_balls.csv", "culling_balls.png", ball_size));
  report.gnuplot_scripts.push_back(gp);
  return report;
}

}  // namespace sdfc::bench
