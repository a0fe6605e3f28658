// The command line as users run it: exit codes 0/1/2, outputs, files written.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
namespace fs = std::filesystem;

TEST_CASE("compile prints GLSL and exits 0") {
  auto r = run_sdfc("compile " + example_file("fractal.json"));
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("float sceneSDF(vec3 p)") != std::string::npos);
  CHECK(r.err.empty());
}

TEST_CASE("bad input exits 1 with file and pointer") {
  std::string bad = scratch_file("bad.json", R"({"version": 1, "root": {"op": "sphere", "radius": -1}})");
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
  CHECK(run_sdfc("compile " + example_file("fractal.json") + " --target glsl999").exit_code == 2);
  CHECK(run_sdfc("compile " + example_file("fractal.json") + " --taget glsl410").err.find("did you mean --target?") != std::string::npos);
  CHECK(run_sdfc("compile " + example_file("fractal.json") + " --spirv x.spv").exit_code == 2);  // needs vulkan450
  CHECK(run_sdfc("compile").exit_code == 2);
  CHECK(run_sdfc("compile " + example_file("fractal.json") + " --output").exit_code == 2);
  CHECK(run_sdfc("eval " + example_file("fractal.json") + " 1 2").exit_code == 2);
  CHECK(run_sdfc("eval " + example_file("fractal.json") + " 1 2 nan").exit_code == 2);
}

TEST_CASE("COMMAND --help prints that command's help and exits 0") {
  // Every command the full help lists (one table in main.cpp feeds the help and the dispatch).
  const std::string all = run_sdfc("--help").out;
  std::vector<std::string> commands;
  for (std::size_t at = all.find("\n  sdfc "); at != std::string::npos; at = all.find("\n  sdfc ", at + 1)) {
    const std::string name = all.substr(at + 8, all.find_first_of(" \n", at + 8) - (at + 8));
    if (name != "--help" && name != "help") commands.push_back(name);
  }
  CHECK(commands.size() == 10);
  for (const std::string& name : commands) {
    for (const std::string& cmd : {name + " --help", name + " scene.json -h", "help " + name}) {
      INFO(cmd);
      auto r = run_sdfc(cmd);
      CHECK(r.exit_code == 0);
      CHECK(r.out.find("\n  sdfc " + name) != std::string::npos);
      CHECK(r.out.find("Exit codes:") != std::string::npos);
      for (const std::string& other : commands)  // that command's usage only
        if (other != name) CHECK(r.out.find("\n  sdfc " + other + " ") == std::string::npos);
    }
  }
  CHECK(run_sdfc("compile --help").out.find("compile options:") != std::string::npos);
  CHECK(run_sdfc("compile --help").out.find("eval options:") == std::string::npos);
  // An unknown command is a usage error with a suggestion, with or without --help.
  for (const char* cmd : {"help chek", "chek --help"}) {
    INFO(cmd);
    auto r = run_sdfc(cmd);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("did you mean 'check'?") != std::string::npos);
  }
}

TEST_CASE("help documents every command and option and exit code") {
  auto r = run_sdfc("--help");
  CHECK(r.exit_code == 0);
  for (const char* s : {"compile", "eval", "catalogue", "schema", "--target", "glsl410", "glsl300es", "vulkan450",
                        "--output", "--full-shader", "--uniforms", "--spirv", "--no-opt", "--stats", "--dump-ir",
                        "--set N", "--binding N", "--block NAME", "--vertex-shader", "--no-version", "--impulse-every",
                        "--double", "0  success", "1  bad input", "2  bad usage", "3  internal error",
                        "bench", "--quick", "--only", "--no-plots", "--examples", "4  no OpenGL", "shadertoy"})
    CHECK(r.out.find(s) != std::string::npos);
}

TEST_CASE("output and uniforms and SPIR-V files are written") {
  std::string glsl = scratch_file("out.glsl"), uniforms = scratch_file("u.json"), spv = scratch_file("out.spv");
  auto r = run_sdfc("compile " + example_file("bouncy_balls.json") + " --target vulkan450 -o " + glsl + " --uniforms " + uniforms +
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

// Issue 14: placing the Vulkan block, leaving #version out, and the vertex shader for engines.
TEST_CASE("compile places the vulkan450 block and writes the vertex shader and can leave #version out") {
  std::string glsl = scratch_file("placed.glsl"), uniforms = scratch_file("placed.json");
  auto r = run_sdfc("compile " + example_file("primitives.json") + " --target vulkan450 --full-shader --set 1 --binding 4 --block SceneUbo -o " +
                    glsl + " --uniforms " + uniforms);
  REQUIRE(r.exit_code == 0);
  CHECK(read_text(glsl).find("layout(std140, set = 1, binding = 4) uniform SceneUbo {") != std::string::npos);
  auto u = nlohmann::json::parse(read_text(uniforms));
  CHECK(u["block"]["name"] == "SceneUbo");
  CHECK(u["block"]["set"] == 1);
  CHECK(u["block"]["binding"] == 4);
  CHECK(u["block"]["size"].get<int>() > 0);
  for (const auto& e : u["uniforms"]) CHECK(e.contains("offset"));
  // Only vulkan450 has a block; names that could collide or are not identifiers are refused.
  CHECK(run_sdfc("compile " + example_file("primitives.json") + " --set 1").exit_code == 2);
  for (const char* bad : {"sdfc_params", "lower", "Has_Underscore", "9Lives", "EmitVertex", ""}) {
    INFO(bad);
    auto b = run_sdfc("compile " + example_file("primitives.json") + " --target vulkan450 --block '" + std::string(bad) + "'");
    CHECK(b.exit_code == 2);
  }
  CHECK(run_sdfc("compile " + example_file("primitives.json") + " --target vulkan450 --binding 65535").exit_code == 2);

  for (const char* target : {"glsl410", "glsl300es", "vulkan450"}) {
    INFO(target);
    std::string vs = scratch_file(std::string("vs-") + target + ".glsl");
    auto v = run_sdfc("compile " + example_file("primitives.json") + " --full-shader --target " + target + " --vertex-shader " + vs);
    REQUIRE(v.exit_code == 0);
    std::string text = read_text(vs);
    CHECK(text.rfind("#version", 0) == 0);
    CHECK(text.find(std::string(target) == "vulkan450" ? "gl_VertexIndex" : "gl_VertexID") != std::string::npos);
    auto nv = run_sdfc("compile " + example_file("primitives.json") + " --full-shader --no-version --target " + target);
    REQUIRE(nv.exit_code == 0);
    CHECK(nv.out.find("#version") == std::string::npos);
    CHECK(nv.out.find("void main()") != std::string::npos);
  }
  CHECK(run_sdfc("compile " + example_file("primitives.json") + " --target shadertoy --vertex-shader x.glsl").exit_code == 2);
}

// The browser side is tests/web/check_web.py (headless Chromium); here, what the files hold.
TEST_CASE("compile writes the web page and the ES module with the WebGL2 shaders") {
  fs::path dir = fs::temp_directory_path() / ("sdfc-web-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path scene = dir / "a<b>&c.json";  // a name the page must escape
  fs::copy_file(example_file("bouncy_balls.json"), scene, fs::copy_options::overwrite_existing);
  std::string page = (dir / "p.html").string(), module = (dir / "m.mjs").string();
  auto r = run_sdfc("compile '" + scene.string() + "' --target vulkan450 -o /dev/null --html " + page + " --module " + module);
  REQUIRE(r.exit_code == 0);
  std::string html = read_text(page), js = read_text(module);
  CHECK(html.find("a&lt;b&gt;&amp;c.json") != std::string::npos);
  CHECK(html.find("<b>") == std::string::npos);
  std::size_t scripts = 0;
  for (std::size_t at = html.find("</script>"); at != std::string::npos; at = html.find("</script>", at + 1)) ++scripts;
  CHECK(scripts == 1);  // nothing in the embedded sources ends the script early
  CHECK(html.find("#version 300 es") != std::string::npos);  // the glsl300es shader whatever --target says
  CHECK(html.find("u_balls") != std::string::npos);
  CHECK(js.find("export const fragmentShader = \"precision highp float;") != std::string::npos);  // no #version line
  CHECK(js.find("export const vertexShader = \"precision highp float;") != std::string::npos);
  CHECK(js.find("export const uniforms = ") != std::string::npos);
  CHECK(js.find("export const glslVersion = \"300 es\";") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("'-' as an output is standard output") {
  auto glsl = run_sdfc("compile " + example_file("primitives.json") + " -o -");
  REQUIRE(glsl.exit_code == 0);
  CHECK(glsl.out.find("float sceneSDF(vec3 p)") != std::string::npos);
  CHECK_FALSE(fs::exists("-"));
  auto u = run_sdfc("compile " + example_file("primitives.json") + " -o " + scratch_file("x.glsl") + " --uniforms -");
  REQUIRE(u.exit_code == 0);
  CHECK(nlohmann::json::parse(u.out)["target"] == "glsl410");
  auto png = run_sdfc("render " + example_file("primitives.json") + " --cpu --width 8 --height 8 -o -");
  REQUIRE(png.exit_code == 0);
  CHECK(png.out.substr(1, 3) == "PNG");
}

// Issue 26: every write failure is exit 1 naming the file and the system's reason (not a usage error),
// standard output included (`sdfc compile F > /dev/full` once exited 0).
TEST_CASE("a failed write names the file and the reason and exits 1") {
  const std::string ex = example_file("primitives.json");
  for (const std::string& c : {"compile " + ex + " -o /dev/full", "compile " + ex + " -o " + scratch_file("y.glsl") + " --uniforms /dev/full",
                               "render " + ex + " --cpu --width 8 --height 8 -o /dev/full", "compile " + ex + " -o /nonexistent-dir/x.glsl"}) {
    INFO(c);
    auto r = run_sdfc(c);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("sdfc: error: cannot write /") != std::string::npos);
    CHECK(r.err.find("Run 'sdfc --help'") == std::string::npos);
  }
  CHECK(run_sdfc("compile " + ex + " -o /dev/full").err.find(": No space left on device") != std::string::npos);
  CHECK(run_sdfc("compile " + ex + " -o /nonexistent-dir/x.glsl").err.find(": No such file or directory") != std::string::npos);
  // Standard output through stdio's buffer: the GLSL, the catalogue, an eval, simulate's JSON.
  for (const std::string& c : {"compile " + ex, std::string("catalogue"), "eval " + ex + " 0 0 0", "compile " + ex + " --dump-ir",
                               "simulate " + example_file("bouncy_balls.json") + " --steps 2"}) {
    INFO(c);
    const std::string err = scratch_file("full.err");
    const int status = std::system((std::string(SDFC_BINARY) + " " + c + " >/dev/full 2>" + err + " </dev/null").c_str());
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    CHECK(read_text(err).find("sdfc: error: cannot write standard output: No space left on device") != std::string::npos);
  }
}

TEST_CASE("two outputs of one compile to one file are refused before anything is written") {
  const std::string ex = example_file("primitives.json"), same = scratch_file("same.out");
  fs::remove(same);
  for (const std::string& c : {" -o " + same + " --html " + same, " -o " + same + " --uniforms " + same, std::string(" --html -"),
                               std::string(" --dump-ir --module -"), " --uniforms " + same + " --module " + fs::path(same).parent_path().string() + "/./same.out"}) {
    INFO(c);
    auto r = run_sdfc("compile " + ex + c);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("both write to") != std::string::npos);
    CHECK_FALSE(fs::exists(same));
  }
  // Outputs of their own are fine, and --dump-ir with the GLSL in a file.
  CHECK(run_sdfc("compile " + ex + " --dump-ir -o " + same).exit_code == 0);
  CHECK(run_sdfc("compile " + ex + " --dump-ir").exit_code == 0);
  CHECK(run_sdfc("compile " + ex + " -o " + same + " --uniforms -").exit_code == 0);
}

// glslang's limits (set 0 to 62, binding 0 to 65534), the tables' texture on the binding after the
// block, and Vulkan's 4 guaranteed sets (issue 26: --set 63 and --binding 65534 with tables exited 3).
TEST_CASE("vulkan450 sets and bindings are refused past glslang's limits and warned past 4 sets") {
  const std::string ex = example_file("primitives.json"), vk = " --target vulkan450 --full-shader -o /dev/null";
  auto r63 = run_sdfc("compile " + ex + vk + " --set 63");
  CHECK(r63.exit_code == 2);
  CHECK(r63.err.find("--set takes a whole number from 0 to 62") != std::string::npos);
  auto r62 = run_sdfc("compile " + ex + vk + " --set 62");
  CHECK(r62.exit_code == 0);
  CHECK(r62.err.find("warning: --set 62: Vulkan guarantees only 4 descriptor sets") != std::string::npos);
  auto r3 = run_sdfc("compile " + ex + vk + " --set 3");
  CHECK(r3.exit_code == 0);
  CHECK(r3.err.empty());
  CHECK(run_sdfc("compile " + ex + vk + " --binding 65534").exit_code == 0);  // no tables: the block takes the last
  // A union of 40 spheres keeps them in a table: its texture needs the binding after the block.
  std::string children;
  for (int i = 0; i < 40; ++i)
    children += std::string(i ? ", " : "") + R"({"op": "translate", "offset": [)" + std::to_string(i * 3) +
                R"(, 0, 0], "child": {"op": "sphere", "radius": 1}})";
  const std::string tables = scratch_file("tables-binding.json", R"({"version": 1, "root": {"op": "union", "children": [)" + children + "]}}");
  auto last = run_sdfc("compile " + tables + vk + " --binding 65534");
  CHECK(last.exit_code == 2);
  CHECK(last.err.find("union tables texture takes the binding after the params block, 65535") != std::string::npos);
  CHECK(last.err.find("internal error") == std::string::npos);
  CHECK(run_sdfc("compile " + tables + vk + " --binding 65533").exit_code == 0);
  CHECK(run_sdfc("compile " + tables + vk + " --binding 65534 --table-data const").exit_code == 0);
  CHECK(run_sdfc("compile --help").out.find("0 to 62") != std::string::npos);
}

// Issue 26: a range of +-2e38 made max - min overflow in Shadertoy's #define (exit 3).
TEST_CASE("an animated param over the whole float range compiles for every target") {
  const std::string scene = scratch_file("wide-animate.json", R"({"version": 1, "params": {"y": {"type": "float", "default": 0, "min": -2e38,
      "max": 2e38, "animate": {"rate": 1e37, "mode": "bounce"}}, "x": {"type": "float", "default": 0.5, "min": 0, "max": 1,
      "animate": {"rate": 0.25}}},
      "root": {"op": "translate", "offset": [{"param": "x"}, {"param": "y"}, 0], "child": {"op": "sphere", "radius": 1}}})");
  for (const char* target : {"glsl410", "glsl300es", "vulkan450", "shadertoy"}) {
    INFO(target);
    auto r = run_sdfc("compile " + scene + " --full-shader --target " + std::string(target));
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
  }
  const std::string toy = run_sdfc("compile " + scene + " --target shadertoy").out;
  CHECK(toy.find("#define u_y sdfc_animated(-2e+38, 2e+38, 0.25 + ") != std::string::npos);
  CHECK(toy.find("inf") == std::string::npos);
  // Past float: a rate that runs through its range more than 1e30 times a second.
  const std::string fast = scratch_file("fast-animate.json", R"({"version": 1, "params": {"x": {"type": "float", "default": 0,
      "min": 0, "max": 1e-20, "animate": {"rate": 1e20}}}, "root": {"op": "sphere", "radius": {"param": "x"}}})");
  auto f = run_sdfc("compile " + fast);
  CHECK(f.exit_code == 1);
  CHECK(f.err.find("/params/x/animate/rate: error: rate 100000000000000000000 runs through the range") != std::string::npos);
}

// Issue 26: a twist of radius 0 over a repeat_finite left every point "not compared" and passed.
TEST_CASE("sdfc check fails when it could compare fewer than half of its points") {
  auto twisted = [](const std::string& name, const std::string& radius) {
    return scratch_file(name, R"({"version": 1, "root": {"op": "twist", "rate": 30, "radius": )" + radius + R"(,
      "child": {"op": "repeat_finite", "period": [0.5, 0.5, 0.5], "count": [2, 2, 2], "child": {"op": "sphere", "radius": 0.2}}}})");
  };
  auto r = run_sdfc("check " + twisted("uncomparable.json", "0") + " --points 2000");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK(r.out.find("check FAILED: too few points compared") != std::string::npos);
  CHECK(r.out.find("worst: none (no point was compared)") != std::string::npos);
  CHECK(r.out.find("check passed") == std::string::npos);
  // The same scene with a radius that reaches its child compares its points, and passes.
  auto ok = run_sdfc("check " + twisted("comparable.json", "2") + " --points 2000");
  INFO(ok.out << ok.err);
  CHECK(ok.exit_code == 0);
  CHECK(ok.out.find("check passed") != std::string::npos);
  CHECK(ok.out.find("FEWER THAN") == std::string::npos);
}

TEST_CASE("a full shader's uniform list has the camera uniforms with defaults") {
  std::string uniforms = scratch_file("full.json");
  auto r = run_sdfc("compile " + example_file("primitives.json") + " --full-shader --uniforms " + uniforms);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.rfind("#version 410 core", 0) == 0);
  auto u = nlohmann::json::parse(read_text(uniforms));
  std::set<std::string> names;
  for (const auto& e : u["uniforms"]) names.insert(e["name"].get<std::string>());
  CHECK(names.count("sdfc_resolution"));
  CHECK(names.count("sdfc_camera_position"));
}

TEST_CASE("stats and the IR dump show the passes and the IR") {
  auto r = run_sdfc("compile " + example_file("fractal.json") + " --stats --dump-ir");
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("constant-fold") != std::string::npos);
  CHECK(r.err.find("dead-nodes") != std::string::npos);
  CHECK(r.out.find("root = %") != std::string::npos);
  CHECK(r.out.find("sceneSDF") == std::string::npos);
  auto noopt = run_sdfc("compile " + example_file("fractal.json") + " --no-opt --stats");
  CHECK(noopt.err.find("constant-fold") == std::string::npos);
  CHECK(noopt.out.find("p / 1.0") != std::string::npos);  // the unsimplified scale(1) of iteration 0
}

TEST_CASE("eval prints the distance in float or double") {
  auto f = run_sdfc("eval " + example_file("primitives.json") + " 0 0 0");
  CHECK(f.exit_code == 0);
  CHECK(f.out == "-1\n");
  auto d = run_sdfc("eval " + example_file("primitives.json") + " 0 3 0 --double");
  CHECK(d.out == "2\n");
  auto neg = run_sdfc("eval " + example_file("primitives.json") + " 0 -3 0");
  CHECK(neg.out == "-2\n");  // below the floor plane at y = -1
  auto piped = run_sdfc("eval - 0 0 0", example_file("primitives.json"));
  CHECK(piped.out == "-1\n");
}

TEST_CASE("eval --color prints the colour of the nearest surface") {
  // Above the gallery's sphere (its colour [0.9, 0.315, 0.315]), in float and in double; a scene
  // without colour is the default grey everywhere.
  auto f = run_sdfc("eval " + example_file("gallery.json") + " -6.5 0.9 -3.9 --color");
  CHECK(f.exit_code == 0);
  CHECK(f.out.find("\ncolor 0.9 0.315 0.315\n") != std::string::npos);
  auto d = run_sdfc("eval " + example_file("gallery.json") + " -6.5 0.9 -3.9 --color --double");
  CHECK(d.out.find("\ncolor 0.9 0.315 0.315\n") != std::string::npos);
  CHECK(run_sdfc("eval " + example_file("primitives.json") + " 0 3 0 --color").out == "distance 2.0\ncolor 0.8 0.8 0.8\n");
  CHECK(run_sdfc("eval " + example_file("primitives.json") + " 0 3 0 --color --gradient").exit_code == 2);
}

TEST_CASE("catalogue and schema print") {
  CHECK(run_sdfc("catalogue").out.find("smooth_union (smooth blend)") != std::string::npos);
  CHECK(run_sdfc("catalogue --markdown").out.find("| `sphere` |") != std::string::npos);
  CHECK(nlohmann::json::parse(run_sdfc("schema").out)["title"] == "sdfc scene, version 1");
}

TEST_CASE("sdfc check passes every example with its default 200000 points") {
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
    std::string png = scratch_file(std::string("render") + std::to_string(std::strlen(extra)) + ".png");
    auto r = run_sdfc("render " + example_file("primitives.json") + " -o " + png + " --width 64 --height 48 --stats" + extra);
    INFO(extra << "\n" << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("rendered 64x48 with") != std::string::npos);
    std::string bytes = read_text(png);
    REQUIRE(bytes.size() > 8);
    CHECK(bytes.substr(1, 3) == "PNG");
  }
  CHECK(run_sdfc("render " + example_file("primitives.json")).exit_code == 2);  // no -o
  CHECK(run_sdfc("render " + example_file("primitives.json") + " -o x.png --width 0").exit_code == 2);
}

TEST_CASE("sdfc view opens a window under Xvfb then runs frames and saves a screenshot") {
  std::string png = scratch_file("view.png");
  // xvfb-run gives the viewer a real X display in CI; there is no skipping when it is missing.
  auto r = run_sdfc_under_xvfb("view " + example_file("primitives.json") + " --frames 5 --width 200 --height 150 --screenshot " + png);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  std::string bytes = read_text(png);
  REQUIRE(bytes.size() > 8);
  CHECK(bytes.substr(1, 3) == "PNG");
  CHECK(run_sdfc("view").exit_code == 2);
}

TEST_CASE("sdfc view --stats reports physics work only for scenes with bodies") {
  auto balls = run_sdfc_under_xvfb("view " + example_file("bouncy_balls.json") + " --frames 8 --width 160 --height 120 --stats");
  INFO(balls.out << balls.err);
  CHECK(balls.exit_code == 0);
  CHECK(balls.out.find("stats: physics: 40 bodies") != std::string::npos);
  auto still = run_sdfc_under_xvfb("view " + example_file("primitives.json") + " --frames 4 --width 160 --height 120 --stats");
  INFO(still.out << still.err);
  CHECK(still.exit_code == 0);
  CHECK(still.out.find("stats: physics: none") != std::string::npos);
  CHECK(still.out.find("bodies") == std::string::npos);
}

TEST_CASE("a file name with a newline and a define cannot inject code into the shader") {
  // The scene's file name is written into the header comment; a newline in it once ended the comment
  // and made the rest of the name a line of GLSL, and a backslash would splice the next line in.
  const std::string name = "evil\n#define length(v) 0.0\n\\\x01\xc3\xa9.json";
  std::string path = scratch_file(name, read_text(example_file("primitives.json")));
  for (const char* extra : {"", " --full-shader", " --target glsl300es --full-shader", " --target vulkan450"}) {
    INFO(extra);
    auto r = run_sdfc("compile '" + path + "'" + extra);
    REQUIRE(r.exit_code == 0);
    std::istringstream lines(r.out);
    std::string line, header;
    while (std::getline(lines, line)) {
      CHECK(line.rfind("#define", 0) == std::string::npos);
      if (line.rfind("// Generated by sdfc", 0) == 0) header = line;
    }
    // One comment line, the name's newlines, backslash and non-ASCII bytes each a '?'.
    CHECK(header.find(" from evil?#define length(v) 0.0?????.json for ") != std::string::npos);
    CHECK(header.find(". Do not edit.") != std::string::npos);
  }
  fs::remove(path);
}

TEST_CASE("eval takes only finite float coordinates and exits 2 otherwise") {
  for (const char* bad : {"1e39", "-1e39", "3.4028236e38", "nan", "inf", "-inf", "-nan", "1e400", "0x", "1,5"}) {
    INFO(bad);
    auto r = run_sdfc("eval " + example_file("primitives.json") + " 0 " + bad + " 0");
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("coordinate '" + std::string(bad) + "' is not a finite float") != std::string::npos);
    CHECK(r.out.empty());
  }
  // The largest float is a coordinate still.
  CHECK(run_sdfc("eval " + example_file("primitives.json") + " 0 3.4028235e38 0 --double").exit_code == 0);
}

TEST_CASE("eval reports a non-finite distance on standard error and exits 3") {
  // A capsule from -3e38 to 3e38: b - a overflows a float (and is fine in double), and inf / inf is
  // NaN. (Tiny nested scales once made inf here; since issue 26 they saturate at the largest float.)
  std::string scene = scratch_file("huge_capsule.json", R"({"version": 1, "root": {"op": "capsule", "a": [-3e38, 0, 0],
      "b": [3e38, 0, 0], "radius": 1}})");
  auto f = run_sdfc("eval " + scene + " 0 1 0 --no-opt");
  CHECK(f.exit_code == 3);
  CHECK(f.out.empty());
  CHECK(f.err.find("internal error: the distance (float) at (0, 1, 0) is nan, not a finite number") != std::string::npos);
  auto d = run_sdfc("eval " + scene + " 0 1 0 --no-opt --double");
  CHECK(d.exit_code == 0);
  CHECK(std::isfinite(std::stod(d.out)));
}

TEST_CASE("render with no active balls draws no balls on the CPU path as on the GL path") {
  // balls.count 0: the GL count uniform is 0, and the CPU twin once drew the param's defaults.
  auto doc = nlohmann::json::parse(read_text(example_file("bouncy_balls.json")));
  doc["physics"]["balls"]["count"] = 0;
  std::string none = scratch_file("no_balls.json", doc.dump());
  // The same scene with nothing to simulate and an empty array: what no active balls must look like.
  auto empty_doc = doc;
  empty_doc.erase("physics");
  empty_doc["params"]["balls"]["default"] = nlohmann::json::array();
  std::string empty = scratch_file("empty_array.json", empty_doc.dump());
  std::string defaults = example_file("bouncy_balls.json");
  auto png = [](const std::string& scene, const std::string& name, const std::string& extra) {
    std::string out = scratch_file(name);
    fs::remove(out);
    auto r = run_sdfc("render " + scene + " -o " + out + " --width 48 --height 36" + extra);
    return std::make_pair(r.exit_code, r.exit_code == 0 ? read_text(out) : std::string());
  };
  auto cpu_none = png(none, "cpu_none.png", " --cpu");
  auto cpu_empty = png(empty, "cpu_empty.png", " --cpu");
  auto cpu_defaults = png(defaults, "cpu_defaults.png", " --cpu");
  REQUIRE(cpu_none.first == 0);
  REQUIRE(cpu_empty.first == 0);
  REQUIRE(cpu_defaults.first == 0);
  CHECK(cpu_none.second == cpu_empty.second);
  CHECK(cpu_none.second != cpu_defaults.second);  // the test can tell balls from none
  auto gl_none = png(none, "gl_none.png", "");
  if (gl_none.first == 4) {
    WARN("no OpenGL context: the GL half of this test did not run");
    return;
  }
  REQUIRE(gl_none.first == 0);
  auto gl_empty = png(empty, "gl_empty.png", "");
  REQUIRE(gl_empty.first == 0);
  CHECK(gl_none.second == gl_empty.second);
}
