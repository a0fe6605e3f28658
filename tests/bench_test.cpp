// The benchmark harness: its accuracy metrics and Pareto front against known answers, the GL
// geometry mode it measures with against the CPU renderer in double, the seed-style baselines
// against the generated shaders, and `sdfc bench --quick` end to end (files, columns, sane values).
// No timing is asserted anywhere: the machines are shared and noisy.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench_support.h"
#include "city_scene.h"
#include "driver.h"
#include "passes/pass.h"
#include "image_metrics.h"
#include "render/cpu_renderer.h"
#include "seed_shaders.h"
#include "support/gl_fixture.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
namespace fs = std::filesystem;

namespace {

bench::GeometryImage flat_image(int w, int h, double t, std::array<double, 3> n) {
  bench::GeometryImage im{w, h, {}, {}, {}};
  for (int i = 0; i < w * h; ++i) {
    im.t.push_back(t);
    im.normal.push_back(n);
    im.steps.push_back(10);
  }
  return im;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  auto it = std::find(header.begin(), header.end(), name);
  REQUIRE(it != header.end());
  return static_cast<std::size_t>(it - header.begin());
}

}  // namespace

TEST_CASE("accuracy metrics: identical renders have no error") {
  auto ref = flat_image(4, 3, 2.0, {0, 0, 1});
  std::vector<unsigned char> rgba(4 * 3 * 4, 100);
  bench::AccuracyErrors e = bench::compare_to_reference(ref, ref, rgba, rgba);
  CHECK(e.mask_mismatch == 0);
  CHECK(e.depth_median == 0);
  CHECK(e.normal_p95_deg == 0);
  CHECK(e.color_mean == 0);
  CHECK(e.color_far == 0);
  CHECK(e.steps_mean == 10);
}

TEST_CASE("accuracy metrics: known errors are measured as such") {
  auto ref = flat_image(10, 10, 2.0, {0, 0, 1});
  auto test = ref;
  // One pixel misses: 1% mask mismatch, excluded from depth and normal errors.
  test.t[0] = -1;
  // Every other hit is 1% too far and its normal tilted by 1 degree about x.
  const double tilt = 3.14159265358979323846 / 180.0;
  for (std::size_t i = 1; i < test.t.size(); ++i) {
    test.t[i] = 2.02;
    test.normal[i] = {0, std::sin(tilt), std::cos(tilt)};
  }
  std::vector<unsigned char> a(400, 100), b(400, 100);
  for (std::size_t i = 0; i < 10; ++i) b[i * 4] = 110;  // ten pixels 10 levels off in red
  bench::AccuracyErrors e = bench::compare_to_reference(ref, test, a, b);
  CHECK(e.mask_mismatch == Approx(0.01));
  CHECK(e.depth_median == Approx(0.01).epsilon(1e-9));  // |2.02 - 2| / 2
  CHECK(e.normal_mean_deg == Approx(1.0).epsilon(1e-9));
  CHECK(e.normal_p95_deg == Approx(1.0).epsilon(1e-9));
  CHECK(e.color_far == Approx(0.1));
  CHECK(bench::far_pixel_share(a, b, 9) == Approx(0.1));
  CHECK(bench::far_pixel_share(a, b, 10) == 0);  // "more than": exactly 10 levels off is not far
  CHECK(e.color_mean == Approx(10.0 * 10.0 / 255.0 / 300.0));
  CHECK_THROWS_AS(bench::compare_to_reference(ref, flat_image(5, 5, 1, {0, 0, 1}), a, b), std::invalid_argument);
}

TEST_CASE("Pareto front: dominated points are off it and ties and extremes on it") {
  // (time, error): (1, 5) and (5, 1) are extremes; (3, 3) is on it; (4, 4) is dominated by (3, 3);
  // (3, 3) twice: neither beats the other, both stay; (6, 1) is dominated by (5, 1).
  std::vector<std::pair<double, double>> p = {{1, 5}, {5, 1}, {3, 3}, {4, 4}, {3, 3}, {6, 1}};
  std::vector<bool> f = bench::pareto_front(p);
  CHECK(f == std::vector<bool>{true, true, true, false, true, false});
  CHECK(bench::quantile({5, 1, 3, 2, 4}, 0.5) == 3);
  CHECK(bench::quantile({5, 1, 3, 2, 4}, 1.0) == 5);
  CHECK(bench::quantile({}, 0.5) == 0);
}

TEST_CASE("median and spread of repeated measurements") {
  bench::Sample s = bench::summarize({4, 1, 3, 2});
  CHECK(s.median == 2.5);
  CHECK(s.min == 1);
  CHECK(s.max == 4);
  CHECK(s.runs == 4);
  int calls = 0;
  bench::Sample t = bench::time_repeated([&] { ++calls; }, 2, 3, 5, 0.0);
  CHECK(t.runs == 3);     // a zero budget stops at the minimum
  CHECK(calls == 2 + 3);  // warm-up runs are not timed but are run
}

TEST_CASE("octahedral normal encoding round-trips in the decoder") {
  for (const std::array<double, 3>& n : std::vector<std::array<double, 3>>{
           {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-0.6, 0.8, 0}, {0.48, -0.6, -0.64}, {-0.36, -0.48, 0.8}}) {
    // The GLSL encoder's formula, in double.
    double l1 = std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]);
    double x = n[0] / l1, y = n[1] / l1;
    if (n[2] < 0) {
      double ex = (1 - std::abs(y)) * (x >= 0 ? 1 : -1), ey = (1 - std::abs(x)) * (y >= 0 ? 1 : -1);
      x = ex;
      y = ey;
    }
    std::array<double, 3> d = decode_octahedral_normal(x, y);
    for (int k = 0; k < 3; ++k) CHECK(d[static_cast<std::size_t>(k)] == Approx(n[static_cast<std::size_t>(k)]).margin(1e-12));
  }
}

TEST_CASE("GL geometry mode agrees with the CPU renderer in double") {
  // A sphere over a plane: the GL hit distances and decoded normals against the double CPU
  // render of the same settings. Depth: within 1e-3 relative (the float march stops within
  // epsilon 5e-4 * t of the surface, and a float t carries 2^-24 relative error per step);
  // normals: within 0.5 degrees (tetrahedral differences with step 5e-4 in float on a unit sphere
  // carry errors of about 2^-24 / 5e-4 = 1e-4 rad, octahedral float encoding far less); steps:
  // the same on at least 95% of pixels. Silhouette pixels may flip: at most 1%.
  Scene s = scene_from(R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
      {"op": "plane", "offset": -1}]}, "render": {"camera": {"position": [0, 2, 5], "target": [0, 0, 0]}}})");
  const int w = 96, h = 72;
  CompileOptions o;
  o.full_shader = true;
  o.mode = RenderMode::Geometry;
  CompileOutput out = compile_scene(s, o, "test.json");
  gl::ImageRenderer gpu(gl_context(), out.glsl, out.uniforms);
  std::vector<float> g = gpu.render_float(w, h);
  std::vector<render::PixelGeometry> cpu;
  render::CpuRenderOptions opts;
  opts.precision = render::Precision::Double;
  opts.geometry = &cpu;
  render::render_cpu(out.module, s.render_settings, RenderMode::Shaded, w, h, opts);
  std::size_t flipped = 0, both = 0, same_steps = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    float t = g[i * 4 + 2];
    bool gl_hit = t >= 0, cpu_hit = cpu[i].t >= 0;
    if (gl_hit != cpu_hit) {
      ++flipped;
      continue;
    }
    same_steps += static_cast<int>(g[i * 4 + 3]) == cpu[i].steps;
    if (!gl_hit) continue;
    ++both;
    CHECK(std::abs(t - cpu[i].t) <= 1e-3 * cpu[i].t);
    auto n = decode_octahedral_normal(g[i * 4], g[i * 4 + 1]);
    double dot = n[0] * cpu[i].normal[0] + n[1] * cpu[i].normal[1] + n[2] * cpu[i].normal[2];
    CHECK(dot >= std::cos(0.5 * 3.14159265358979323846 / 180.0));
  }
  CHECK(both > cpu.size() / 2);
  CHECK(flipped <= cpu.size() / 100);
  CHECK(same_steps >= cpu.size() * 95 / 100);
}

TEST_CASE("the seed-style baselines draw the same pictures as the generated shaders") {
  // If a baseline drifted from its scene, its frame-time ratio would compare different work.
  // Tolerance: at most 2% of pixels more than 16 levels apart (normals by forward instead of
  // tetrahedral differences shift colours by a few levels; silhouettes may flip a pixel or two).
  bench::BenchOptions o;
  o.examples_dir = source_dir() + "/examples";
  const int w = 120, h = 120;
  CompileOptions co;
  co.full_shader = true;
  {
    Scene balls = bench::load_example(o, "bouncy_balls");
    CompileOutput out = compile_scene(balls, co, "bouncy_balls.json");
    gl::ImageRenderer generated(gl_context(), out.glsl, out.uniforms);
    bench::BaselineShader seed = bench::seed_balls_shader(balls.render_settings, 64);
    gl::ImageRenderer baseline(gl_context(), seed.fragment, seed.uniforms);
    const Param& centres = balls.params[static_cast<std::size_t>(balls.find_param("balls"))];
    std::vector<float> pos(centres.default_value.begin(), centres.default_value.end());
    baseline.set_uniform_values("ballPos", pos);
    baseline.set_uniform_values("ballCount", {static_cast<float>(pos.size() / 3)});
    baseline.set_uniform_values("visibleSize", {0.5f});
    baseline.set_uniform_values("blending", {0.6f});
    std::vector<unsigned char> a = generated.render(w, h), b = baseline.render(w, h);
    CHECK(bench::far_pixel_share(a, b, 16) <= 0.02);
    // And the check can fail: a baseline with other ball sizes is told apart.
    baseline.set_uniform_values("visibleSize", {0.3f});
    CHECK(bench::far_pixel_share(a, baseline.render(w, h), 16) > 0.02);
  }
  for (int depth : {0, 3, 6}) {
    INFO("fractal depth " << depth);
    Scene fractal = bench::load_example(o, "fractal", [&](nlohmann::json& doc) { doc["params"]["iterations"]["default"] = depth; });
    CompileOutput out = compile_scene(fractal, co, "fractal.json");
    gl::ImageRenderer generated(gl_context(), out.glsl, out.uniforms);
    bench::BaselineShader seed = bench::seed_fractal_shader(fractal.render_settings);
    gl::ImageRenderer baseline(gl_context(), seed.fragment, seed.uniforms);
    baseline.set_uniform_values("fractalIteration", {static_cast<float>(depth)});
    CHECK(bench::far_pixel_share(generated.render(w, h), baseline.render(w, h), 16) <= 0.02);
  }
}

TEST_CASE("sdfc bench --quick writes every CSV and plot with sane values") {
  fs::path dir = fs::temp_directory_path() / ("sdfc-bench-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto r = run_sdfc("bench --quick --out " + dir.string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("[frames 1/") != std::string::npos);  // progress is shown
  for (const char* f : {"summary.md", "frames.csv", "accuracy.csv", "interp.csv", "compile.csv", "culling_city.csv",
                        "culling_balls.csv", "frames_balls.png", "frames_fractal.png", "accuracy_fractal.png",
                        "accuracy_bouncy_balls.png", "accuracy_fractal.gp", "culling_city.png", "culling_balls.png",
                        "physics.csv"}) {
    INFO(f);
    CHECK(fs::exists(dir / f));
    if (fs::exists(dir / f)) CHECK(fs::file_size(dir / f) > 100);
  }

  // Physics on the scene: three ball counts (quick); the balls in the bowl are queried every step,
  // each at most once, and the baseline makes no query by construction.
  auto physics = read_csv((dir / "physics.csv").string());
  REQUIRE(physics.size() == 1 + 3);
  for (std::size_t i = 1; i < physics.size(); ++i) {
    const auto& ph = physics[0];
    double balls = std::stod(physics[i][column(ph, "balls")]);
    double queries = std::stod(physics[i][column(ph, "scene_queries_per_step")]);
    CHECK(std::stod(physics[i][column(ph, "with_scene_us_median")]) > 0);
    CHECK(std::stod(physics[i][column(ph, "walls_only_us_median")]) > 0);
    CHECK(queries > 0);
    CHECK(queries <= balls);
  }
  CHECK(read_text((dir / "summary.md").string()).find("## Physics on the scene") != std::string::npos);

  auto frames = read_csv((dir / "frames.csv").string());
  REQUIRE(frames.size() == 1 + 5 + 5);  // header, five ball counts, five depths (quick, one size)
  const auto& fh = frames[0];
  for (std::size_t i = 1; i < frames.size(); ++i) {
    double ms = std::stod(frames[i][column(fh, "generated_ms")]), base = std::stod(frames[i][column(fh, "baseline_ms")]);
    double ratio = std::stod(frames[i][column(fh, "baseline_over_generated")]);
    CHECK(ms > 0);
    CHECK(base > 0);
    CHECK(ratio == Approx(base / ms).epsilon(1e-3));
    // The baseline draws the same scene: at most 2% of pixels differ, 3% at fractal depth 8, whose
    // smallest holes (4 / 2^8 units) are below a pixel at this size, so that the two shaders'
    // different float operations for the same fold decide them differently (2.00% there with the
    // shadow step cap at 0.5, 2.02% at 2).
    const bool deep = frames[i][column(fh, "scene")] == "fractal" && std::stoi(frames[i][column(fh, "count")]) >= 8;
    CHECK(std::stod(frames[i][column(fh, "image_difference")]) <= (deep ? 0.03 : 0.02));
    CHECK(std::stod(frames[i][column(fh, "steps_per_pixel")]) >= 1);
    CHECK(std::stod(frames[i][column(fh, "evaluations_per_pixel")]) >= std::stod(frames[i][column(fh, "steps_per_pixel")]));
  }

  auto acc = read_csv((dir / "accuracy.csv").string());
  const auto& ah = acc[0];
  std::size_t defaults = 0, on_front = 0;
  for (std::size_t i = 1; i < acc.size(); ++i) {
    const auto& row = acc[i];
    INFO(row[column(ah, "scene")] << " " << row[column(ah, "config")]);
    CHECK(std::stod(row[column(ah, "time_ms")]) > 0);
    double mask = std::stod(row[column(ah, "mask_mismatch")]);
    CHECK(mask >= 0);
    CHECK(mask <= 1);
    on_front += row[column(ah, "pareto")] == "1";
    if (row[column(ah, "config")] == "default" || row[column(ah, "backend")] != "gl") {
      // The defaults and both interpreters are close to the reference: under 1% of pixels flip and
      // the mean colour error is under 1% (2.5 levels): the tolerances the GL-vs-CPU image tests use.
      ++defaults;
      CHECK(mask < 0.01);
      CHECK(std::stod(row[column(ah, "color_mean")]) < 0.01);
    }
  }
  CHECK(defaults == 2 * 3);  // per quick scene: GL default, CPU float, CPU double
  CHECK(on_front >= 2);      // each scene's front has at least its fastest configuration
  // Every CSV row has as many cells as its header (a comma inside a cell would break that).
  for (const char* f : {"frames.csv", "accuracy.csv", "interp.csv", "compile.csv", "culling_city.csv", "culling_balls.csv"}) {
    auto rows = read_csv((dir / f).string());
    for (std::size_t i = 1; i < rows.size(); ++i) {
      INFO(f << " row " << i);
      CHECK(rows[i].size() == rows[0].size());
    }
  }
  auto interp = read_csv((dir / "interp.csv").string());
  REQUIRE(interp.size() == 6);
  CHECK(interp[1][0] == "native C++ -O2 (baseline)");
  CHECK(std::stod(interp[1][column(interp[0], "vs_native")]) == 1.0);
  auto compile = read_csv((dir / "compile.csv").string());
  CHECK(compile.size() == 1 + 4);

  // Culling, quick: the city at 10 and 40 objects, with tables, written out and unculled, all
  // drawn; balls 1, 40, 256.
  auto city = read_csv((dir / "culling_city.csv").string());
  REQUIRE(city.size() == 1 + 3 * 2);
  const auto& ch = city[0];
  for (std::size_t i = 1; i < city.size(); ++i) {
    const auto& row = city[i];
    auto v = [&](const char* name) { return std::stod(row[column(ch, name)]); };
    const std::string variant = row[column(ch, "variant")];
    bool culled = variant == "tables" || variant == "written out";
    INFO(row[column(ch, "objects")] << " " << variant);
    CHECK((culled || variant == "unculled"));
    CHECK(v("glsl_bytes") > 0);
    CHECK((culled ? v("box_tests") > 0 : v("box_tests") == 0));
    CHECK(v("compile_ms") > 0);
    CHECK(v("link_ms") > 0);
    CHECK(v("first_frame_ms") > 0);
    CHECK(v("whole_render_ms") == Approx(v("compile_ms") + v("link_ms") + v("first_frame_ms")).epsilon(1e-3));
    CHECK(v("frame_ms") > 0);
    CHECK(v("frame_min_ms") <= v("frame_ms"));
    CHECK(v("frame_ms") <= v("frame_max_ms"));
    if (row[column(ch, "objects")] == "10") {
      CHECK(v("frame_vs_10") == 1);
      CHECK(v("whole_render_vs_10") == 1);
    }
    CHECK(v("unculled_over_tables_frame") > 0);
    if (variant == "written out") {
      // Measured on GL only: the interpreter does not depend on how the shader writes a union.
      CHECK(std::isnan(v("interp_mpoints_per_s")));
      continue;
    }
    if (row[column(ch, "objects")] == "10") CHECK(v("interp_vs_10") == 1);
    CHECK(v("steps_per_pixel") >= 1);
    CHECK(v("evaluations_per_pixel") >= v("steps_per_pixel"));
    CHECK(v("ns_per_evaluation") > 0);
    CHECK(v("interp_mpoints_per_s") > 0);
    // A hard union: the culled values are the unculled ones, so the pictures match (ray clipping
    // may move a silhouette pixel).
    if (variant == "tables") CHECK(v("image_difference") <= 0.01);
  }
  auto cb = read_csv((dir / "culling_balls.csv").string());
  REQUIRE(cb.size() == 1 + 3);
  const auto& bh = cb[0];
  for (std::size_t i = 1; i < cb.size(); ++i) {
    const auto& row = cb[i];
    auto v = [&](const char* name) { return std::stod(row[column(bh, name)]); };
    INFO("balls " << row[column(bh, "balls")]);
    CHECK(v("culled_ms") > 0);
    CHECK(v("unculled_ms") > 0);
    CHECK(v("handwritten_ms") > 0);
    CHECK(v("handwritten_over_culled") == Approx(v("handwritten_ms") / v("culled_ms")).epsilon(1e-3));
    CHECK(v("steps_per_pixel") >= 1);
    CHECK(v("evaluations_per_pixel") >= v("steps_per_pixel"));
    CHECK(v("difference_vs_handwritten") <= 0.02);  // the hand-written shader draws the same balls
    CHECK(v("difference_vs_unculled") <= 0.01);
  }
  fs::remove_all(dir);
}

TEST_CASE("the bench's city is scripts/gen-city.py's byte for byte and examples/city.json is its 100") {
  // 100 objects: every suite that loops over the examples draws it on llvmpipe, whose compile time
  // grows with the code (docs/benchmarks.md, "Culling"); the bench generates the larger ones.
  CHECK(read_text(source_dir() + "/examples/city.json") == bench::city_scene_json(100, 1));
  CHECK_THROWS_AS(bench::city_scene_json(0), std::invalid_argument);
  CHECK_THROWS_AS(bench::city_scene_json(bench::kCityMaxCount + 1), std::invalid_argument);
  if (std::system("python3 --version >/dev/null 2>&1") != 0) {
    WARN("python3 is not installed: the script is not run");
    return;
  }
  fs::path out = fs::temp_directory_path() / ("sdfc-city-" + std::to_string(::getpid()) + ".json");
  for (int count : {1, 2, 7, 30})
    for (int seed : {0, 1, 9}) {
      INFO("count " << count << ", seed " << seed);
      std::string cmd = "python3 '" + source_dir() + "/scripts/gen-city.py' --count " + std::to_string(count) + " --seed " +
                        std::to_string(seed) + " --out '" + out.string() + "'";
      REQUIRE(std::system(cmd.c_str()) == 0);
      CHECK(read_text(out.string()) == bench::city_scene_json(count, static_cast<std::uint64_t>(seed)));
    }
  fs::remove(out);
}

TEST_CASE("the generated city validates and is bounded above and culls its one union") {
  for (int count : {1, 10, 100}) {
    INFO(count << " objects");
    Scene s = scene_from(bench::city_scene_json(count));
    CompileOutput out = compile_scene(s, CompileOptions{}, "city.json");
    Bounds b = scene_bounds(out.module);
    // The floor plane leaves x, z and the depth unbounded; the buildings' tops bound y.
    CHECK(!b.bounded(0));
    CHECK(!b.bounded(2));
    CHECK(b.lo[1] == -kInf);
    CHECK(std::isfinite(b.hi[1]));
    CHECK(b.hi[1] > 0.5);
    CHECK(b.hi[1] < 13);
  }
}

TEST_CASE("without OpenGL the GL sections exit 4 and say why while the CPU sections still run") {
  // No EGL vendor library: as on a machine without Mesa's EGL.
  const std::string no_gl = "env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent-sdfc.json ";
  fs::path dir = fs::temp_directory_path() / ("sdfc-bench-nogl-" + std::to_string(::getpid()));
  auto r = run_sdfc("bench --quick --only frames --no-plots --out " + dir.string(), "", no_gl);
  CHECK(r.exit_code == 4);
  CHECK(run_sdfc("bench --quick --only culling --no-plots --out " + dir.string(), "", no_gl).exit_code == 4);
  CHECK(r.err.find("the frames, accuracy and culling sections need OpenGL 4.1 through EGL") != std::string::npos);
  auto cpu = run_sdfc("bench --quick --only interp --no-plots --out " + dir.string(), "", no_gl);
  CHECK(cpu.exit_code == 0);
  CHECK(fs::exists(dir / "interp.csv"));
  fs::remove_all(dir);
}

TEST_CASE("sdfc bench rejects unknown sections and arguments") {
  auto r = run_sdfc("bench --only frams");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("unknown section 'frams'") != std::string::npos);
  CHECK(r.err.find("did you mean 'frames'") != std::string::npos);
  CHECK(run_sdfc("bench scene.json").exit_code == 2);
  // Bad input, not a crash: a folder without the examples, an output path under a file.
  auto missing = run_sdfc("bench --only interp --examples /nonexistent-sdfc-examples --no-plots");
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("cannot read the example /nonexistent-sdfc-examples/fractal.json") != std::string::npos);
  auto unwritable = run_sdfc("bench --only compile --out " + source_dir() + "/README.md/sub --no-plots");
  CHECK(unwritable.exit_code == 1);
  CHECK(unwritable.err.find("cannot create the output folder") != std::string::npos);
}
