// sdfc: the command-line front end. The table of commands (dispatch, help, did-you-mean) and main(),
// which maps outcomes to exit codes; each command is in a file of its own (commands.h).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "cli/cli_args.h"
#include "cli/commands.h"
#include "driver.h"

namespace {

using namespace sdfc;
using namespace sdfc::cli;

// The one list of commands: dispatch, the help text and the did-you-mean of an unknown command all
// read it, so a command added here is documented and suggested with nothing else to keep in step.
struct Command {
  std::string_view name;
  std::string_view synopsis;     // after "sdfc NAME "; a line after the first is a continuation
  std::string_view description;  // lines, printed from column 33
  std::string_view options;      // the "NAME options:" section of the help, or empty
  int (*run)(int argc, char** argv);
};

const Command kCommands[] = {
    {"compile",
     "SCENE [options]",
     "compile a scene to GLSL (validated by glslang)",
     "  --target T         glsl410 (default; OpenGL 4.1 core), glsl300es (WebGL2),\n"
     "                     vulkan450 (Vulkan GLSL; params in a std140 block, by default at set 0,\n"
     "                     binding 0),\n"
     "                     shadertoy (no uniforms: params become constants; with --full-shader a\n"
     "                     mainImage to paste into Shadertoy's Image tab)\n"
     "  -o, --output FILE  write the GLSL to FILE instead of standard output (every FILE of compile\n"
     "                     and render may be '-', standard output; SCENE may be '-', standard input;\n"
     "                     a failed write, e.g. a full disk, is an error)\n"
     "  --full-shader      write a complete fragment shader (camera uniforms, raymarcher, shading)\n"
     "                     instead of the snippet that defines float sceneSDF(vec3 p) (and, for a\n"
     "                     scene with colour, vec3 sceneColor(vec3 p): spec/nodes.md, \"Colour\")\n"
     "  --uniforms FILE    write the uniforms the shader declares (name, type, default, range, whether\n"
     "                     the host must set it) as JSON, with has_color, the camera, the instance\n"
     "                     groups' size and padding and the tables' unit (spec/scene-format.md, \"Outputs\")\n"
     "  --spirv FILE       write SPIR-V of the full fragment shader (needs --target vulkan450)\n"
     "  --spirv-vertex FILE\n"
     "                     write SPIR-V of the full-screen vertex shader (needs --target vulkan450;\n"
     "                     with --spirv, the pipeline's two stages, entry points main)\n"
     "  --set N, --binding N, --block NAME\n"
     "                     vulkan450: put the params' std140 block at descriptor set N (0 to 62, default\n"
     "                     0; a warning above 3, since Vulkan guarantees only 4 sets), binding N (0 to\n"
     "                     65534, default 0; the union tables' texture takes the next binding, so 65533\n"
     "                     at most for a scene with tables) and call it NAME (an upper-case letter, then\n"
     "                     letters and digits; default SdfcParams); --uniforms then gives each member's\n"
     "                     std140 offset, size and array stride and the block's size\n"
     "  --vertex-shader FILE\n"
     "                     also write the full-screen vertex shader for the target (one triangle from\n"
     "                     gl_VertexID: draw 3 vertices with no vertex buffer); not for shadertoy\n"
     "  --html FILE        also write a self-contained web page that draws the scene with WebGL2 (the\n"
     "                     glsl300es full shader; drag to orbit, wheel to zoom, a slider per param with a\n"
     "                     range; add ?bare to its address to hide the panel)\n"
     "  --module FILE      also write an ES module with the WebGL2 shaders (no #version line), the\n"
     "                     uniform list and a uniforms object for three.js's RawShaderMaterial\n"
     "  --no-version       leave the #version line out of the output (for hosts that write their own,\n"
     "                     such as three.js's RawShaderMaterial); the code is validated with it\n"
     "  --no-opt           skip the optimization passes\n"
     "  --no-cull          emit every union child unconditionally and march rays to max_distance (no\n"
     "                     bounds culling or ray clipping; the render block's \"cull\": false does the same)\n"
     "  --no-tables        with culling, write out every union child instead of keeping 16 or more\n"
     "                     children of one shape as data walked by a loop (spec/nodes.md, \"Union tables\")\n"
     "  --table-data W     where that data lives: texture (default: the RGBA32F texture sdfc_tables,\n"
     "                     whose texels the --uniforms JSON carries, for the host to upload) or const\n"
     "                     (const arrays in the code: self-contained, but drivers limit constant data;\n"
     "                     Shadertoy output always uses const arrays)\n"
     "  --stats            print node counts before and after each pass, the scene's Lipschitz bound,\n"
     "                     each node whose factor is above 1 with where it is divided (or that it\n"
     "                     reaches the root), its bounding box, how many unions are culled and how\n"
     "                     many children are in tables (to standard error)\n"
     "  --dump-ir          print the IR as text to standard output instead of the GLSL\n"
     "                     (the optimized IR; with --no-opt the lowered one)\n",
     cmd_compile},
    {"eval",
     "SCENE X Y Z [options]",
     "evaluate the scene's distance at a point on the CPU; each coordinate\n"
     "a finite float (a magnitude of at most 3.4028235e38), else exit 2;\n"
     "a NaN or infinite result is reported as an internal error, exit 3",
     "  --double           evaluate in double precision (the reference) instead of float (as GLSL)\n"
     "  --gradient         also print the gradient (exact, by dual numbers in double) and central\n"
     "                     differences beside it as a cross-check\n"
     "  --color            also print the colour of the surface nearest the point (\"color R G B\",\n"
     "                     linear RGB; the default grey where no colour reaches), as sceneColor\n"
     "                     computes it\n"
     "  --no-opt           evaluate the unoptimized IR\n"
     "  --no-cull          evaluate every union child (the value may differ only where culling keeps a\n"
     "                     bound: spec/nodes.md, \"Culling\")\n",
     cmd_eval},
    {"check",
     "SCENE [--points N] [--seed S]",
     "run the generated GLSL on headless OpenGL (EGL) and hold it, the\n"
     "float interpreter and the unoptimized IR against the double-precision\n"
     "interpreter on N points (default 200000); exit 0 within the tolerance\n"
     "policy (spec/tolerance.md), 1 outside it or where the renderer cannot\n"
     "run the shader (llvmpipe's 65535 loop passes per point); progress on\n"
     "standard error",
     "",
     cmd_check},
    {"fuzz",
     "[--graphs N] [--seed S] [--points P] [--no-shrink]",
     "generate N random scenes (default 100; seeds S, S+1, ...) covering every\n"
     "node kind, and check each as `check` does on P points (default 2000);\n"
     "on a failure, shrink the scene to a minimal one that still fails, print\n"
     "it as JSON, and exit 1; progress on standard error. A scene whose\n"
     "shader llvmpipe cannot run (its loop limit) is drawn again from a\n"
     "seed derived from its own",
     "",
     cmd_fuzz},
    {"render",
     "SCENE -o OUT.png [--width W] [--height H] [--heatmap] [--cpu] [--stats]\n"
     "                    [--time T] [--seed S] [--no-cull]",
     "render the scene's full shader headless (EGL; default 640x480) with its\n"
     "render block's camera, shading and effects; --heatmap draws march steps\n"
     "per pixel; --cpu renders the same image with the float interpreter;\n"
     "--time T draws the scene at T seconds (0 to 3600; default 0): params\n"
     "with \"animate\" at their values then, and the physics block's bodies\n"
     "simulated up to T (seed S, default 1) where they are then; --stats also\n"
     "prints \"physics: none\" or the bodies, steps, contacts and scene\n"
     "queries; --no-cull draws without bounds culling and ray clipping",
     "",
     cmd_render},
    {"simulate",
     "SCENE --steps N [--seed S] [--impulse-every K] [--stats]",
     "run the scene's physics alone for N fixed steps (a random impulse on\n"
     "every ball at step 0, and every K steps if K > 0; seed S, default 1)\n"
     "and print the final body positions and velocities as JSON (17\n"
     "significant digits: the same scene, steps and seed print the same\n"
     "bytes); --stats prints to stderr the contacts, resets and, with\n"
     "physics.collide_with_scene, the scene queries per step",
     "",
     cmd_simulate},
    {"view",
     "SCENE [--width W] [--height H] [--frames N] [--screenshot FILE] [--stats]\n"
     "                    [--no-panel]",
     "open the scene in a window (GLFW, OpenGL 4.1): orbit with the left mouse\n"
     "button, zoom with the wheel, fly with WASD (Q/E down/up, shift faster),\n"
     "R resets the camera, H hides and shows the panels (--no-panel starts\n"
     "them hidden), Esc quits; a panel with every param, the march\n"
     "settings, shaded or heat-map mode, the scene's effects, and frame times\n"
     "(at most 40% of the window's width; its text shrinks in a small window).\n"
     "The scene reloads when its file changes (an invalid edit shows its\n"
     "errors and keeps the last good scene). --frames N exits after N frames,\n"
     "--screenshot saves the last one, --stats prints frame work each second",
     "",
     cmd_view},
    {"bench",
     "[--quick] [--out DIR] [--only SECTIONS] [--no-plots] [--examples DIR]",
     "measure what accuracy and scene size cost (docs/benchmarks.md): frame\n"
     "time against ball count and fractal depth vs a hand-written seed-style\n"
     "shader (frames), time against error over the march settings vs a\n"
     "double-precision reference with its Pareto front (accuracy), interpreter\n"
     "throughput vs native C++ (interp), compile time against graph size\n"
     "(compile), and what bounds culling buys on a generated city (culled with\n"
     "union tables, culled and written out, unculled) and on 1 to 1024\n"
     "balls, culled vs unculled vs hand-written (culling), and physics step\n"
     "time against ball count with and without collision with the scene,\n"
     "with its scene queries per step (physics).\n"
     "Writes CSV files, gnuplot PNG plots and summary.md into DIR\n"
     "(default bench-out); progress goes to standard error. --only takes a\n"
     "comma-separated list of the sections; --quick takes about 90 seconds\n"
     "on 2 cores (llvmpipe), the full run about 15 minutes. Exit 4 when the\n"
     "frames, accuracy or culling section cannot get an OpenGL context",
     "",
     cmd_bench},
    {"catalogue",
     "[--markdown]",
     "list the node kinds (--markdown: the table in spec/nodes.md)",
     "",
     cmd_catalogue},
    {"schema",
     "",
     "print the JSON Schema of the scene format (spec/scene.schema.json)",
     "",
     cmd_schema},
};

constexpr std::string_view kHelpTitle = "sdfc - compiles signed-distance-field scenes (JSON node graphs) to GLSL\n";
constexpr std::string_view kExitCodes =
    "Exit codes:\n"
    "  0  success\n"
    "  1  bad input: the scene is invalid (diagnostics on standard error as FILE:/json/pointer: error: ...);\n"
    "     an output that could not be written (\"cannot write PATH: REASON\", standard output too);\n"
    "     for check and fuzz: a comparison outside the tolerance policy, or one that compared fewer\n"
    "     than half of its points; for bench: an --examples folder without the example scenes\n"
    "  2  bad usage: unknown command or option, missing or malformed argument (e.g. an eval\n"
    "     coordinate that is not a finite float), two outputs to one file, a --set or --binding\n"
    "     past glslang's limits\n"
    "  3  internal error: a bug in sdfc (please report it with the scene), e.g. eval computing a\n"
    "     NaN or infinite distance\n"
    "  4  no OpenGL: check, fuzz, render and bench (frames, accuracy, culling) could not create a headless\n"
    "     OpenGL context, or view could not open a window\n";
constexpr std::string_view kHelpFooter = "The scene format is documented in spec/scene-format.md; node kinds in spec/nodes.md.\n";

// One command's lines of the usage list: its synopsis, then its description from column 33 (on the
// synopsis's last line when that leaves room).
std::string usage_lines(const Command& c) {
  constexpr std::size_t kColumn = 33;
  std::string out = "  sdfc " + std::string(c.name) + (c.synopsis.empty() ? "" : " ") + std::string(c.synopsis);
  std::size_t line_start = out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1;
  std::string_view rest = c.description;
  bool first = true;
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string_view line = rest.substr(0, nl);
    if (first && out.size() - line_start + 2 <= kColumn) out += std::string(kColumn - (out.size() - line_start), ' ');
    else out += "\n" + std::string(kColumn, ' ');
    out += line;
    first = false;
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
  }
  return out + "\n";
}

// `sdfc --help`: every command, every options section, the exit codes. `sdfc COMMAND --help`: that
// command's usage and options, and the exit codes.
std::string help_text(const Command* only) {
  std::string out = std::string(kHelpTitle) + "\nUsage:\n";
  for (const Command& c : kCommands)
    if (!only || only == &c) out += usage_lines(c);
  if (!only) out += "  sdfc --help | --version\n  sdfc help COMMAND              one command's help (also: sdfc COMMAND --help)\n";
  for (const Command& c : kCommands)
    if ((!only || only == &c) && !c.options.empty()) out += "\n" + std::string(c.name) + " options:\n" + std::string(c.options);
  out += "\n" + std::string(kExitCodes) + "\n" + std::string(kHelpFooter);
  if (only) out += "'sdfc --help' lists every command.\n";
  return out;
}

const Command* find_command(std::string_view name) {
  for (const Command& c : kCommands)
    if (c.name == name) return &c;
  return nullptr;
}

int run(int argc, char** argv) {
  if (argc < 2) return usage_error("no command given");
  std::string cmd = argv[1];
  // Help: `sdfc --help` (and `sdfc help`) for everything; `sdfc help COMMAND` (`--help COMMAND`) and
  // `sdfc COMMAND --help` for one command. An unknown COMMAND gets the did-you-mean below either way.
  bool help = cmd == "--help" || cmd == "-h" || cmd == "help";
  if (help && argc > 2) cmd = argv[2];
  else
    for (int i = 2; i < argc; ++i) help |= std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0;
  const Command* command = find_command(cmd);
  if (help && (command || cmd == "help" || cmd == "--help" || cmd == "-h")) {
    print_out(help_text(command));
    return kExitOk;
  }
  if (cmd == "--version") {
    std::printf("sdfc %s\n", SDFC_VERSION);
    return kExitOk;
  }
  if (command) return command->run(argc, argv);
  std::vector<std::string> names;
  for (const Command& c : kCommands) names.emplace_back(c.name);
  std::string hint = did_you_mean(cmd, names);
  return usage_error("unknown command '" + cmd + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int code = run(argc, argv);
    // What went to standard output through stdio's buffer (the GLSL, a report): a write that failed
    // there (`sdfc compile F > /dev/full`) loses data, and says so.
    errno = 0;
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) throw WriteError{"standard output", system_reason(errno)};
    return code;
  } catch (const WriteError& e) {
    std::fprintf(stderr, "sdfc: error: cannot write %s: %s\n", e.path.c_str(), e.reason.c_str());
    return kExitBadInput;
  } catch (const UsageError& e) {
    return usage_error(e.message);
  } catch (const OptionError& e) {
    return usage_error(e.what());
  } catch (const InternalError& e) {
    std::fprintf(stderr, "sdfc: %s\n", e.what());
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sdfc: internal error: %s\n", e.what());
    return kExitInternal;
  }
}
