// The command line as users run it: exit codes 0/1/2, outputs, files written.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
namespace fs = std::filesystem;

namespace {
std::string temp_file(const std::string& name, const std::string& content = "") {
  fs::path dir = fs::temp_directory_path() / ("sdfc-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path p = dir / name;
  if (!content.empty()) std::ofstream(p, std::ios::binary) << content;
  return p.string();
}
std::string example(const std::string& name) { return source_dir() + "/examples/" + name; }
}  // namespace

TEST_CASE("compile prints GLSL and exits 0") {
  auto r = run_sdfc("compile " + example("fractal.json"));
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("float sceneSDF(vec3 p)") != std::string::npos);
  CHECK(r.err.empty());
}

TEST_CASE("bad input exits 1 with file and pointer") {
  std::string bad = temp_file("bad.json", R"({"version": 1, "root": {"op": "sphere", "radius": -1}})");
  auto r = run_sdfc("compile " + bad);
  CHECK(r.exit_code == 1);
  CHECK(r.err == bad + ":/root/radius: error: radius -1 is out of range (radius must be >= 0)\n");
  CHECK(r.out.empty());
  auto missing = run_sdfc("compile /nonexistent/scene.json");
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("cannot open the file") != std::string::npos);
  auto dir = run_sdfc("compile " + source_dir());
  CHECK(dir.exit_code == 1);
}

TEST_CASE("bad usage exits 2") {
  CHECK(run_sdfc("").exit_code == 2);
  CHECK(run_sdfc("compyle x.json").err.find("did you mean 'compile'?") != std::string::npos);
  CHECK(run_sdfc("compile " + example("fractal.json") + " --target glsl999").exit_code == 2);
  CHECK(run_sdfc("compile " + example("fractal.json") + " --taget glsl410").err.find("did you mean --target?") != std::string::npos);
  CHECK(run_sdfc("compile " + example("fractal.json") + " --spirv x.spv").exit_code == 2);  // needs vulkan450
  CHECK(run_sdfc("compile").exit_code == 2);
  CHECK(run_sdfc("compile " + example("fractal.json") + " --output").exit_code == 2);
  CHECK(run_sdfc("eval " + example("fractal.json") + " 1 2").exit_code == 2);
  CHECK(run_sdfc("eval " + example("fractal.json") + " 1 2 nan").exit_code == 2);
}

TEST_CASE("COMMAND --help prints the help and exits 0") {
  for (const char* cmd : {"bench --help", "render -h", "compile scene.json --help"}) {
    INFO(cmd);
    auto r = run_sdfc(cmd);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("sdfc bench [--quick]") != std::string::npos);
  }
}

TEST_CASE("help documents every command, option and exit code") {
  auto r = run_sdfc("--help");
  CHECK(r.exit_code == 0);
  for (const char* s : {"compile", "eval", "catalogue", "schema", "--target", "glsl410", "glsl300es", "vulkan450",
                        "--output", "--full-shader", "--uniforms", "--spirv", "--no-opt", "--stats", "--dump-ir",
                        "--double", "0  success", "1  bad input", "2  bad usage", "3  internal error",
                        "bench", "--quick", "--only", "--no-plots", "--examples", "4  no OpenGL", "shadertoy"})
    CHECK(r.out.find(s) != std::string::npos);
}

TEST_CASE("output, uniforms and SPIR-V files are written") {
  std::string glsl = temp_file("out.glsl"), uniforms = temp_file("u.json"), spv = temp_file("out.spv");
  auto r = run_sdfc("compile " + example("bouncy_balls.json") + " --target vulkan450 -o " + glsl + " --uniforms " + uniforms +
                    " --spirv " + spv);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.empty());
  CHECK(read_text(glsl).find("uniform SdfcParams") != std::string::npos);
  auto u = nlohmann::json::parse(read_text(uniforms));
  CHECK(u["target"] == "vulkan450");
  CHECK(u["block"]["binding"] == 0);
  bool found_balls = false;
  for (const auto& e : u["uniforms"])
    if (e["name"] == "u_balls") {
      found_balls = true;
      CHECK(e["array_size"] == 64);
      CHECK(e["default"].size() == 40);
    }
  CHECK(found_balls);
  CHECK(fs::file_size(spv) > 100);
  CHECK(fs::file_size(spv) % 4 == 0);
}

TEST_CASE("a full shader's uniform list has the camera uniforms with defaults") {
  std::string uniforms = temp_file("full.json");
  auto r = run_sdfc("compile " + example("primitives.json") + " --full-shader --uniforms " + uniforms);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.rfind("#version 410 core", 0) == 0);
  auto u = nlohmann::json::parse(read_text(uniforms));
  std::set<std::string> names;
  for (const auto& e : u["uniforms"]) names.insert(e["name"].get<std::string>());
  CHECK(names.count("u_resolution"));
  CHECK(names.count("u_camera_position"));
}

TEST_CASE("stats and the IR dump show the passes and the IR") {
  auto r = run_sdfc("compile " + example("fractal.json") + " --stats --dump-ir");
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("constant-fold") != std::string::npos);
  CHECK(r.err.find("dead-nodes") != std::string::npos);
  CHECK(r.out.find("root = %") != std::string::npos);
  CHECK(r.out.find("sceneSDF") == std::string::npos);
  auto noopt = run_sdfc("compile " + example("fractal.json") + " --no-opt --stats");
  CHECK(noopt.err.find("constant-fold") == std::string::npos);
  CHECK(noopt.out.find("p / 1.0") != std::string::npos);  // the unsimplified scale(1) of iteration 0
}

TEST_CASE("eval prints the distance in float or double") {
  auto f = run_sdfc("eval " + example("primitives.json") + " 0 0 0");
  CHECK(f.exit_code == 0);
  CHECK(f.out == "-1\n");
  auto d = run_sdfc("eval " + example("primitives.json") + " 0 3 0 --double");
  CHECK(d.out == "2\n");
  auto neg = run_sdfc("eval " + example("primitives.json") + " 0 -3 0");
  CHECK(neg.out == "-2\n");  // below the floor plane at y = -1
  auto piped = run_sdfc("eval - 0 0 0", example("primitives.json"));
  CHECK(piped.out == "-1\n");
}

TEST_CASE("catalogue and schema print") {
  CHECK(run_sdfc("catalogue").out.find("smooth_union (smooth blend)") != std::string::npos);
  CHECK(run_sdfc("catalogue --markdown").out.find("| `sphere` |") != std::string::npos);
  CHECK(nlohmann::json::parse(run_sdfc("schema").out)["title"] == "sdfc scene, version 1");
}

TEST_CASE("sdfc check passes every example with its default 200,000 points") {
  for (const auto& path : example_paths()) {
    auto r = run_sdfc("check " + path);
    INFO(path << "\n" << r.out << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("200000 points") != std::string::npos);
    CHECK(r.out.find("check passed") != std::string::npos);
    CHECK(r.out.find("FAIL") == std::string::npos);
  }
}

TEST_CASE("sdfc fuzz runs seeded graphs and reports them") {
  auto r = run_sdfc("fuzz --graphs 5 --seed 42 --points 500");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("5 passed, 0 failed") != std::string::npos);
  CHECK(run_sdfc("fuzz --graphs 0").exit_code == 2);
  CHECK(run_sdfc("check " + source_dir() + "/examples/fractal.json --points 10").exit_code == 2);
}

TEST_CASE("sdfc render writes PNGs on the GL and CPU paths") {
  for (const char* extra : {"", " --cpu", " --heatmap", " --heatmap --cpu"}) {
    std::string png = temp_file(std::string("render") + std::to_string(std::strlen(extra)) + ".png");
    auto r = run_sdfc("render " + example("primitives.json") + " -o " + png + " --width 64 --height 48 --stats" + extra);
    INFO(extra << "\n" << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("rendered 64x48 with") != std::string::npos);
    std::string bytes = read_text(png);
    REQUIRE(bytes.size() > 8);
    CHECK(bytes.substr(1, 3) == "PNG");
  }
  CHECK(run_sdfc("render " + example("primitives.json")).exit_code == 2);  // no -o
  CHECK(run_sdfc("render " + example("primitives.json") + " -o x.png --width 0").exit_code == 2);
}

TEST_CASE("sdfc view opens a window under Xvfb, runs frames and saves a screenshot") {
  std::string png = temp_file("view.png");
  // xvfb-run gives the viewer a real X display in CI; there is no skipping when it is missing.
  auto r = run_sdfc_under_xvfb("view " + example("primitives.json") + " --frames 5 --width 200 --height 150 --screenshot " + png);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  std::string bytes = read_text(png);
  REQUIRE(bytes.size() > 8);
  CHECK(bytes.substr(1, 3) == "PNG");
  CHECK(run_sdfc("view").exit_code == 2);
}

TEST_CASE("sdfc view --stats reports physics work only for scenes with bodies") {
  auto balls = run_sdfc_under_xvfb("view " + example("bouncy_balls.json") + " --frames 8 --width 160 --height 120 --stats");
  INFO(balls.out << balls.err);
  CHECK(balls.exit_code == 0);
  CHECK(balls.out.find("stats: physics: 40 bodies") != std::string::npos);
  auto still = run_sdfc_under_xvfb("view " + example("primitives.json") + " --frames 4 --width 160 --height 120 --stats");
  INFO(still.out << still.err);
  CHECK(still.exit_code == 0);
  CHECK(still.out.find("stats: physics: none") != std::string::npos);
  CHECK(still.out.find("bodies") == std::string::npos);
}
