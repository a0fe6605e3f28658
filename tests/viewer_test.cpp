// The viewer: sdfc_viewer_demo in a real window under Xvfb (xvfb-run), its screenshots read back, hot
// reload driven by editing a scene file while it runs; and the GL-free scene state behind its panel.
// Xvfb is a test dependency (scripts/install-deps.sh --with-tests): without it these tests fail.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <stb/stb_image.h>
#include <sys/wait.h>
#include <thread>

#include "support/scene_samples.h"
#include "support/test_util.h"
#include "viewer/scene_state.h"

using namespace sdfc;
using namespace sdfc::test;
namespace fs = std::filesystem;
using viewer::CompiledScene;
using viewer::ParamControl;
using viewer::SceneState;

namespace {

fs::path temp_dir() {
  fs::path dir = fs::temp_directory_path() / ("sdfc-viewer-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

void write_file(const fs::path& p, const std::string& content) { std::ofstream(p, std::ios::binary) << content; }

// Replaces the file in one step, as editors that save by rename do, so the viewer never polls a
// half-written file.
void replace_file(const fs::path& p, const std::string& content) {
  fs::path tmp = p.string() + ".tmp";
  write_file(tmp, content);
  fs::rename(tmp, p);
}

std::string shell_quote(const std::string& s) { return "'" + s + "'"; }

// Every viewer run in a fresh X server of its own; `timeout` bounds a run that hangs.
std::string viewer_command(const std::string& args) {
  REQUIRE(std::system("command -v xvfb-run >/dev/null 2>&1") == 0);  // fail, not skip: Xvfb is required
  return "timeout 120 xvfb-run -a -s '-screen 0 1280x1024x24' " + shell_quote(SDFC_VIEWER_BINARY) + " " + args;
}

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

struct Run {
  int exit_code;
  std::string out, err;
};

Run run_shell(const std::string& command, const std::string& name) {
  fs::path dir = temp_dir();
  fs::path out = dir / (name + ".out"), err = dir / (name + ".err");
  int status = std::system((command + " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null").c_str());
  return {exit_code(status), read_text(out.string()), read_text(err.string())};
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  bool varied(int x0) const {  // some pixel at x >= x0 differs from another
    for (int y = 0; y < height; ++y)
      for (int x = x0; x < width; ++x)
        for (int c = 0; c < 3; ++c)
          if (rgb[(static_cast<std::size_t>(y) * width + x) * 3 + c] != rgb[static_cast<std::size_t>(x0) * 3 + c]) return true;
    return false;
  }
};

Image read_png(const std::string& path) {
  Image img;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &img.width, &img.height, &channels, 3);
  INFO(path << ": " << (data ? "" : stbi_failure_reason()));
  REQUIRE(data != nullptr);
  img.rgb.assign(data, data + static_cast<std::size_t>(img.width) * img.height * 3);
  stbi_image_free(data);
  return img;
}

bool scale_first_sphere(nlohmann::json& j, double factor) {
  if (j.is_object() && j.value("op", "") == "sphere" && j.contains("radius") && j["radius"].is_number()) {
    j["radius"] = j["radius"].get<double>() * factor;
    return true;
  }
  if (j.is_object() || j.is_array())
    for (auto& child : j)
      if (scale_first_sphere(child, factor)) return true;
  return false;
}

// Waits until the file contains `text` `times` times, or the viewer has exited (its rc file exists).
bool wait_for(const fs::path& file, const std::string& text, int times, const fs::path& rc_file) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(file);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int found = 0;
    for (std::size_t at = s.find(text); at != std::string::npos; at = s.find(text, at + 1)) ++found;
    if (found >= times) return true;
    if (fs::exists(rc_file)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

SceneState load_state(const std::string& path) {
  SceneState s;
  std::string diagnostics;
  bool ok = s.load(path, nullptr, &diagnostics);
  INFO(diagnostics);
  REQUIRE(ok);
  return s;
}

CompiledScene compile_state(const SceneState& s) {
  CompiledScene c;
  std::string diagnostics;
  bool ok = s.compile(c, &diagnostics);
  INFO(diagnostics);
  REQUIRE(ok);
  return c;
}

ParamControl& control(SceneState& s, const std::string& name) {
  for (auto& p : s.params())
    if (p.name == name) return p;
  FAIL("no control for " << name);
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("every example opens and renders 20 frames and saves its last one") {
  for (const auto& path : example_paths()) {
    std::string name = fs::path(path).stem().string();
    std::string png = (temp_dir() / (name + ".png")).string();
    fs::remove(png);
    // Not square, so a transposed or unflipped read-back would show in the size.
    Run r = run_shell(viewer_command(shell_quote(path) + " --frames 20 --width 240 --height 160 --screenshot " + shell_quote(png)),
                      "example-" + name);
    INFO(path << "\nstdout:\n" << r.out << "\nstderr:\n" << r.err);
    REQUIRE(r.exit_code == 0);
    Image img = read_png(png);
    CHECK(img.width == 240);
    CHECK(img.height == 160);
    // The panel sits at the left, at most 40% of the width: the right half is the raymarched scene.
    CHECK(img.varied(img.width / 2));
  }
}

TEST_CASE("a scene with union tables looks the same in the viewer as in sdfc render") {
  // 200 children of five shapes, 40 of each: five tables, read from the tables' texture that the
  // viewer must upload and bind as sdfc render does.
  fs::path dir = temp_dir(), scene = dir / "tables.json", shot = dir / "tables-view.png", render = dir / "tables-render.png";
  nlohmann::json doc = scattered_union("union", 200, 5);
  doc["render"] = {{"camera", {{"position", {0, 14, 30}}, {"target", {0, 0, 0}}, {"fov", 50}}}, {"shading", "lit"}};
  write_file(scene, doc.dump());
  RunResult compiled = run_sdfc("compile " + shell_quote(scene.string()) + " --stats -o /dev/null");
  INFO(compiled.err);
  REQUIRE(compiled.err.find("tables (texture") != std::string::npos);
  Run v = run_shell(viewer_command(shell_quote(scene.string()) + " --frames 3 --width 240 --height 160 --screenshot " +
                                   shell_quote(shot.string())),
                    "tables");
  INFO("viewer stderr:\n" << v.err);
  REQUIRE(v.exit_code == 0);
  RunResult r = run_sdfc("render " + shell_quote(scene.string()) + " -o " + shell_quote(render.string()) + " --width 240 --height 160");
  INFO("render stderr:\n" << r.err);
  REQUIRE(r.exit_code == 0);
  Image a = read_png(shot.string()), b = read_png(render.string());
  REQUIRE(a.width == b.width);
  REQUIRE(a.height == b.height);
  // The right half (the panel covers part of the left): the same shader and camera, so colours
  // agree but for rounding where the viewer's orbit camera recomputes the render block's position;
  // a texture left unbound would read zeros and draw another picture.
  std::size_t far_off = 0, pixels = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = a.width / 2; x < a.width; ++x, ++pixels) {
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        std::size_t i = (static_cast<std::size_t>(y) * a.width + x) * 3 + c;
        worst = std::max(worst, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
      }
      far_off += worst > 8;
    }
  CHECK(far_off <= pixels / 50);
  CHECK(a.varied(a.width / 2));
}

// Issue 26: a key hides the panel for screenshots (--no-panel starts so), and the panel keeps to at
// most 40% of a small window's width.
TEST_CASE("the panel hides for screenshots and keeps to 40 percent of a small window") {
  fs::path dir = temp_dir(), scene = dir / "panel.json";
  write_file(scene, R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
      {"op": "translate", "offset": [0, -1, 0], "child": {"op": "box", "half_size": [3, 0.1, 3]}}]},
      "render": {"camera": {"position": [0, 2, 6], "target": [0, 0, 0], "fov": 50}}})");
  const int w = 200, h = 150;  // below 800 x 600: the panel's text is scaled down
  auto shoot = [&](const std::string& name, const std::string& flags) {
    fs::path png = dir / (name + ".png");
    fs::remove(png);
    Run r = run_shell(viewer_command(shell_quote(scene.string()) + " --frames 3 --width " + std::to_string(w) + " --height " +
                                     std::to_string(h) + " --screenshot " + shell_quote(png.string()) + flags),
                      name);
    INFO(name << " stderr:\n" << r.err);
    REQUIRE(r.exit_code == 0);
    return read_png(png.string());
  };
  Image with = shoot("with-panel", ""), without = shoot("without-panel", " --no-panel");
  fs::path rendered = dir / "panel-render.png";
  RunResult r = run_sdfc("render " + shell_quote(scene.string()) + " -o " + shell_quote(rendered.string()) + " --width " +
                         std::to_string(w) + " --height " + std::to_string(h));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  Image render = read_png(rendered.string());
  REQUIRE(with.width == w);
  REQUIRE(without.width == w);
  REQUIRE(render.width == w);
  // Without the panel the whole frame is the scene: sdfc render's image but for the orbit camera's
  // rounding (as the tables test: at most 2% of pixels more than 8 levels apart).
  std::size_t far_from_render = 0, panel_pixels = 0, panel_right = 0;
  const int panel_edge = static_cast<int>(0.4 * w) + 8 + 1;  // the panel's margin (8) and a pixel of rounding
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int to_render = 0, to_panel = 0;
      for (int c = 0; c < 3; ++c) {
        std::size_t i = (static_cast<std::size_t>(y) * w + x) * 3 + c;
        to_render = std::max(to_render, std::abs(int(without.rgb[i]) - int(render.rgb[i])));
        to_panel = std::max(to_panel, std::abs(int(without.rgb[i]) - int(with.rgb[i])));
      }
      far_from_render += to_render > 8;
      if (to_panel > 8) {
        ++panel_pixels;
        panel_right += x >= panel_edge;
      }
    }
  CHECK(far_from_render <= static_cast<std::size_t>(w * h) / 50);
  CHECK(panel_pixels > static_cast<std::size_t>(w * h) / 20);  // the panel is drawn when not hidden
  CHECK(panel_right == 0);                                     // and only in the left 40%
}

TEST_CASE("hot reload: an edit is picked up and an invalid edit keeps the last good scene") {
  fs::path dir = temp_dir();
  fs::path scene = dir / "reload.json", out = dir / "reload.out", err = dir / "reload.err", rc = dir / "reload.rc";
  fs::path png = dir / "reload.png";
  for (const auto& f : {out, err, rc, png}) fs::remove(f);
  std::string original = read_text(source_dir() + "/examples/primitives.json");
  write_file(scene, original);
  nlohmann::json edited = nlohmann::json::parse(original);
  REQUIRE(scale_first_sphere(edited, 1.3));

  // At most 60 frames a second (the viewer's frame cap), so 300 frames outlast the edits below,
  // which wait on the viewer's own output rather than on the clock.
  std::string command = viewer_command(shell_quote(scene.string()) + " --frames 300 --width 160 --height 120 --stats --screenshot " +
                                       shell_quote(png.string()));
  REQUIRE(std::system(("(" + command + " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) +
                       " </dev/null; echo $? >" + shell_quote(rc.string()) + ") &").c_str()) == 0);
  auto report = [&] { return "stdout:\n" + read_text(out.string()) + "\nstderr:\n" + read_text(err.string()); };

  REQUIRE(wait_for(out, "stats:", 1, rc));  // a second in: the window is up and the file watched
  replace_file(scene, edited.dump(2));
  INFO(report());
  REQUIRE(wait_for(out, "reloaded " + scene.string(), 1, rc));
  replace_file(scene, "{\"version\": 1, \"root\": {\"op\": \"sphere\", \"radius\": ");
  REQUIRE(wait_for(out, "kept the last good scene", 1, rc));
  replace_file(scene, original);
  REQUIRE(wait_for(out, "reloaded " + scene.string(), 2, rc));
  REQUIRE(wait_for(rc, "\n", 1, dir / "never"));

  INFO(report());
  CHECK(read_text(rc.string()) == "0\n");
  CHECK(read_text(err.string()).find(scene.string() + ":1:") != std::string::npos);  // the JSON syntax error, with its place
  CHECK(read_text(out.string()).find("scene changed: reloaded") != std::string::npos);
  Image img = read_png(png.string());
  CHECK(img.varied(img.width / 2));
}

TEST_CASE("an invalid initial scene exits 1 with its diagnostics before any window") {
  fs::path bad = temp_dir() / "bad.json";
  write_file(bad, R"({"version": 1, "root": {"op": "sphere", "radius": -1}})");
  // No display at all: the scene is checked first, so this needs no X server.
  Run r = run_shell("env -u DISPLAY -u WAYLAND_DISPLAY " + shell_quote(SDFC_VIEWER_BINARY) + " " + shell_quote(bad.string()), "bad");
  CHECK(r.exit_code == 1);
  CHECK(r.err == bad.string() + ":/root/radius: error: radius -1 is out of range (radius must be >= 0)\n");
  CHECK(r.out.empty());
  Run missing = run_shell(shell_quote(SDFC_VIEWER_BINARY) + " /nonexistent/scene.json", "missing");
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("/nonexistent/scene.json") != std::string::npos);
}

TEST_CASE("no display exits 4 with a clear message") {
  Run r = run_shell("env -u DISPLAY -u WAYLAND_DISPLAY " + shell_quote(SDFC_VIEWER_BINARY) + " " +
                        shell_quote(source_dir() + "/examples/primitives.json") + " --frames 1",
                    "no-display");
  CHECK(r.exit_code == 4);
  CHECK(r.err.find("cannot open a window") != std::string::npos);
}

TEST_CASE("the demo's usage errors exit 2") {
  CHECK(run_shell(shell_quote(SDFC_VIEWER_BINARY), "usage-none").exit_code == 2);
  CHECK(run_shell(shell_quote(SDFC_VIEWER_BINARY) + " a.json --frames -1", "usage-frames").exit_code == 2);
  CHECK(run_shell(shell_quote(SDFC_VIEWER_BINARY) + " a.json --bogus", "usage-option").exit_code == 2);
}

TEST_CASE("panel state: a static param recompiles to a different shader but a uniform param does not") {
  SceneState s = load_state(source_dir() + "/examples/fractal.json");
  ParamControl& iterations = control(s, "iterations");
  CHECK(iterations.is_static);
  CHECK(iterations.whole);  // it feeds iterate's count
  std::string before = compile_state(s).glsl;
  iterations.value[0] = 2;
  std::string fewer = compile_state(s).glsl;
  CHECK(fewer != before);
  CHECK(fewer.size() < before.size());
  iterations.value[0] = 4;
  CHECK(compile_state(s).glsl == before);

  SceneState sym = load_state(source_dir() + "/examples/symmetry.json");
  ParamControl& blend = control(sym, "blend");
  CHECK_FALSE(blend.is_static);
  std::string shader = compile_state(sym).glsl;
  blend.value[0] = blend.slider_max[0];
  CHECK(compile_state(sym).glsl == shader);  // a uniform: the viewer only uploads the new value
}

TEST_CASE("panel state: a static value outside a field's range is a diagnostic and not a crash") {
  fs::path p = temp_dir() / "static_radius.json";
  write_file(p, R"({"version": 1,
    "params": {"r": {"type": "float", "default": 1, "min": -1, "max": 2, "static": true}},
    "root": {"op": "sphere", "radius": {"param": "r"}}})");
  SceneState s = load_state(p.string());
  ParamControl& r = control(s, "r");
  CHECK_FALSE(r.whole);
  r.value[0] = -0.5f;
  CompiledScene c;
  std::string diagnostics;
  CHECK_FALSE(s.compile(c, &diagnostics));
  CHECK(diagnostics.find("param \"r\"") != std::string::npos);
  r.value[0] = 1.5f;
  CHECK(s.compile(c, &diagnostics));
}

TEST_CASE("panel state: a vec3 param that only colours gets a colour picker") {
  fs::path p = temp_dir() / "colour_param.json";
  write_file(p, R"({"version": 1,
    "params": {"tint": {"type": "vec3", "default": [0.9, 0.4, 0.1], "min": 0, "max": 1},
               "both": {"type": "vec3", "default": [0.5, 0.5, 0.5], "min": 0, "max": 1},
               "at": {"type": "vec3", "default": [1, 0, 0]}},
    "root": {"op": "union", "children": [
      {"op": "sphere", "radius": 1, "color": {"param": "tint"}},
      {"op": "color", "color": {"param": "both"}, "child": {"op": "translate", "offset": {"param": "at"},
       "child": {"op": "box", "half_size": {"param": "both"}}}}]}})");
  SceneState s = load_state(p.string());
  CHECK(control(s, "tint").colour);
  CHECK_FALSE(control(s, "both").colour);  // it also sizes a box: sliders
  CHECK_FALSE(control(s, "at").colour);
  // The colour reaches the shader as a uniform: moving it needs no recompile.
  CHECK(compile_state(s).glsl.find("uniform vec3 u_tint") != std::string::npos);
}

TEST_CASE("panel state: effect toggles exist only for what the render block enables") {
  SceneState prims = load_state(source_dir() + "/examples/primitives.json");
  SceneState plain;
  fs::path p = temp_dir() / "plain.json";
  write_file(p, R"({"version": 1, "root": {"op": "sphere", "radius": 1}})");
  plain = load_state(p.string());
  CHECK_FALSE(plain.has_shadows());
  CHECK_FALSE(plain.has_ambient_occlusion());
  CHECK_FALSE(plain.has_fog());
  if (!prims.has_shadows()) return;  // the example's render block decides; nothing to switch off otherwise
  CHECK(compile_state(prims).glsl.find("sdfc_shadow") != std::string::npos);
  prims.choices().shadows = false;
  CHECK(compile_state(prims).glsl.find("sdfc_shadow") == std::string::npos);
  prims.choices().mode = RenderMode::Heatmap;
  CHECK(compile_state(prims).glsl != compile_state(load_state(source_dir() + "/examples/primitives.json")).glsl);
}

TEST_CASE("panel state: the culling checkbox starts from the render block and switches culling and clipping") {
  SceneState city = load_state(source_dir() + "/examples/city.json");
  CHECK(city.choices().cull);
  std::string culled = compile_state(city).glsl;
  CHECK(culled.find("sdfc_box_distance") != std::string::npos);
  CHECK(culled.find("sdfc_clip") != std::string::npos);
  city.choices().cull = false;
  std::string plain = compile_state(city).glsl;
  CHECK(plain.find("sdfc_box_distance") == std::string::npos);
  CHECK(plain.find("sdfc_clip") == std::string::npos);
  fs::path p = temp_dir() / "nocull.json";
  write_file(p, R"({"version": 1, "render": {"cull": false}, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
    {"op": "translate", "offset": [3, 0, 0], "child": {"op": "sphere", "radius": 1}},
    {"op": "translate", "offset": [6, 0, 0], "child": {"op": "sphere", "radius": 1}}]}})");
  CHECK_FALSE(load_state(p.string()).choices().cull);
}

TEST_CASE("panel state: a reload keeps the sliders the edit did not touch") {
  fs::path p = temp_dir() / "keep.json";
  auto scene = [](double a_default, double b_default) {
    return R"({"version": 1, "params": {
      "a": {"type": "float", "default": )" + std::to_string(a_default) + R"(, "min": 0, "max": 2},
      "b": {"type": "float", "default": )" + std::to_string(b_default) + R"(, "min": 0, "max": 2},
      "c": {"type": "vec3", "default": [0, 0, 0]}},
      "root": {"op": "translate", "offset": {"param": "c"}, "child": {"op": "smooth_union", "k": {"param": "a"},
               "children": [{"op": "sphere", "radius": {"param": "b"}}, {"op": "box", "half_size": 0.5}]}}})";
  };
  write_file(p, scene(0.5, 1));
  SceneState s = load_state(p.string());
  ParamControl& c = control(s, "c");
  CHECK(c.components == 3);
  CHECK(c.slider_min[0] == -1.0f);  // no bounds: default +- a span
  CHECK(c.slider_max[0] == 1.0f);
  control(s, "a").value[0] = 1.5f;
  control(s, "b").value[0] = 1.5f;
  write_file(p, scene(0.5, 0.25));
  SceneState next;
  std::string diagnostics;
  REQUIRE(next.load(p.string(), &s, &diagnostics));
  CHECK(control(next, "a").value[0] == 1.5f);   // same default in the file: the slider stays
  CHECK(control(next, "b").value[0] == 0.25f);  // the edit changed it: the file wins
  write_file(p, "{");
  SceneState broken = next;
  CHECK_FALSE(broken.load(p.string(), &next, &diagnostics));
  CHECK(diagnostics.find(p.string()) != std::string::npos);
  CHECK(control(broken, "a").value[0] == 1.5f);  // a failed load changes nothing
}

TEST_CASE("file watcher: a change is seen once and a missing file is no change") {
  fs::path p = temp_dir() / "watched.json";
  write_file(p, "1");
  viewer::FileWatcher w(p, std::chrono::milliseconds(0));
  auto now = std::chrono::steady_clock::now();
  CHECK_FALSE(w.poll(now));
  fs::last_write_time(p, fs::last_write_time(p) + std::chrono::seconds(1));
  CHECK(w.poll(now));
  CHECK_FALSE(w.poll(now));
  fs::remove(p);
  CHECK_FALSE(w.poll(now));
  write_file(p, "2");
  fs::last_write_time(p, fs::last_write_time(p) + std::chrono::seconds(5));
  CHECK(w.poll(now));
}
