// sdfc: the command-line front end. Parses arguments, runs the driver, maps outcomes to exit codes.
#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string_view>

#include "bench.h"
#include "catalogue/docs.h"
#include "check/sample_points.h"
#include "gl/shader_check.h"
#include "gl/image_renderer.h"
#include "physics/world.h"
#include "render/cpu_renderer.h"
#include "viewer/viewer.h"
#include "driver.h"
#include "web/web_export.h"
#include "eval/eval.h"
#include "support/float_format.h"

namespace {

using namespace sdfc;

struct UsageError {
  std::string message;
};

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "sdfc: error: %s\nRun 'sdfc --help' for usage.\n", msg.c_str());
  return kExitBadUsage;
}

// A file (or standard output) that could not be written: exit 1 with the path and the system's
// reason, as for a scene that cannot be read (not exit 2: the command line was fine).
struct WriteError {
  std::string path, reason;
};

std::string system_reason(int error) { return error ? std::strerror(error) : "write error"; }

std::string shown_path(const std::string& path) { return path == "-" ? "standard output" : path; }

// "-" is standard output. A write that fails, at once or when the buffer is flushed (a full disk,
// /dev/full), throws WriteError naming the path and the system's reason.
void write_file(const std::string& path, const void* data, std::size_t size) {
  errno = 0;
  if (path == "-") {
    std::fwrite(data, 1, size, stdout);
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) throw WriteError{shown_path(path), system_reason(errno)};
    return;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw WriteError{path, system_reason(errno)};
  const bool written = std::fwrite(data, 1, size, f) == size && std::fflush(f) == 0;
  const int error = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) throw WriteError{path, system_reason(written ? errno : error)};
}

// Standard output for what may pass stdio's buffer (the GLSL, the IR, a report): written and flushed
// at once, so that a failed write is caught with its own reason (main() flushes the rest at the end).
void print_out(const std::string& text) { write_file("-", text.data(), text.size()); }

struct Args {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;  // name, value ("" for flags)
  bool has(const std::string& name) const {
    for (const auto& [n, v] : options)
      if (n == name) return true;
    return false;
  }
  std::string get(const std::string& name) const {
    for (const auto& [n, v] : options)
      if (n == name) return v;
    return "";
  }
};

Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& flags,
                const std::vector<std::string>& valued) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "-o") s = "--output";
    // Anything strtod reads whole is a (negative) number, not an option: "-1", "-.5", "-inf", "-nan".
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    const bool number = end != s.c_str() && *end == '\0';
    if (s.size() > 1 && s[0] == '-' && !number) {
      if (std::find(flags.begin(), flags.end(), s) != flags.end()) {
        a.options.push_back({s, ""});
      } else if (std::find(valued.begin(), valued.end(), s) != valued.end()) {
        if (i + 1 >= argc) throw UsageError{s + " needs a value"};
        a.options.push_back({s, argv[++i]});
      } else {
        std::vector<std::string> all = flags;
        all.insert(all.end(), valued.begin(), valued.end());
        std::string hint = did_you_mean(s, all);
        throw UsageError{"unknown option " + s + (hint.empty() ? "" : "; did you mean " + hint + "?")};
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

// Two outputs of one command to one file would leave only the one written last (and two to standard
// output would interleave): refused before anything is written. The main output (the first option)
// goes to standard output when not given.
void refuse_shared_outputs(const Args& a, const std::vector<std::string>& options) {
  std::vector<std::pair<std::string, std::string>> seen;  // option, file (canonical where it can be)
  if (a.has("--dump-ir")) seen.push_back({"--dump-ir", "-"});  // the IR goes to standard output
  for (const auto& option : options) {
    // The main output goes to standard output by default, unless --dump-ir takes its place there.
    if (!a.has(option) && (option != options.front() || a.has("--dump-ir"))) continue;
    const std::string given = a.has(option) ? a.get(option) : "-";
    std::error_code ec;
    std::string file = given == "-" ? given : std::filesystem::weakly_canonical(given, ec).string();
    if (ec || file.empty()) file = given;
    for (const auto& [other, other_file] : seen)
      if (other_file == file)
        throw UsageError{(a.has(other) || other == "--dump-ir" ? other : other + " (standard output, when not given)") + " and " + option +
                         " both write to " + (given == "-" ? "standard output" : "'" + given + "'") +
                         ": give each output a file of its own"};
    seen.push_back({option, file});
  }
}

std::string describe_bounds(const Bounds& b) {
  if (b.empty) return "empty (the scene is nowhere)";
  if (!b.any_side()) return "unbounded";
  auto side = [](double v) { return std::isfinite(v) ? shortest_double(v) : std::string(v < 0 ? "-inf" : "inf"); };
  std::string s = "[" + side(b.lo[0]) + ", " + side(b.lo[1]) + ", " + side(b.lo[2]) + "] to [" + side(b.hi[0]) + ", " +
                  side(b.hi[1]) + ", " + side(b.hi[2]) + "]";
  if (b.growth != 1) s += " (growth " + shortest_double(b.growth) + ")";
  return s;
}

int report(const DiagnosticSink& sink) {
  std::fputs(sink.format_all().c_str(), stderr);
  return kExitBadInput;
}

std::size_t count_arg(const Args& a, const std::string& name, std::size_t fallback, std::size_t lo, std::size_t hi) {
  if (!a.has(name)) return fallback;
  const std::string v = a.get(name);
  char* end = nullptr;
  unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-' || n < lo || n > hi)
    throw UsageError{name + " takes a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + v + "'"};
  return static_cast<std::size_t>(n);
}

int cmd_compile(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--full-shader", "--no-opt", "--no-cull", "--no-tables", "--stats", "--dump-ir", "--no-version"},
                      {"--target", "--output", "--uniforms", "--spirv", "--spirv-vertex", "--table-data", "--set", "--binding",
                       "--block", "--vertex-shader", "--html", "--module"});
  if (a.positional.size() != 1) throw UsageError{"compile takes one scene file"};
  CompileOptions opt;
  if (a.has("--target") && !parse_target(a.get("--target"), opt.target))
    throw UsageError{"unknown target '" + a.get("--target") + "' (glsl410, glsl300es, vulkan450 or shadertoy)"};
  opt.optimize = !a.has("--no-opt");
  opt.cull = !a.has("--no-cull");
  opt.tables = !a.has("--no-tables");
  if (a.has("--table-data")) {
    const std::string where = a.get("--table-data");
    if (where == "const") opt.table_data = TableData::Constants;
    else if (where != "texture") throw UsageError{"unknown --table-data '" + where + "' (texture or const)"};
  }
  opt.full_shader = a.has("--full-shader");
  opt.spirv = a.has("--spirv");
  if (opt.spirv && opt.target != Target::Vulkan450) throw UsageError{"--spirv needs --target vulkan450"};
  opt.spirv_vertex = a.has("--spirv-vertex");
  if (opt.spirv_vertex && opt.target != Target::Vulkan450) throw UsageError{"--spirv-vertex needs --target vulkan450"};
  if ((a.has("--set") || a.has("--binding") || a.has("--block")) && opt.target != Target::Vulkan450)
    throw UsageError{"--set, --binding and --block place the vulkan450 uniform block: they need --target vulkan450"};
  opt.vulkan.set = static_cast<int>(count_arg(a, "--set", 0, 0, kMaxVulkanSet));
  // The tables' texture takes the next binding: compile_scene refuses a scene with tables at the last.
  opt.vulkan.binding = static_cast<int>(count_arg(a, "--binding", 0, 0, kMaxVulkanBinding));
  if (opt.vulkan.set >= kVulkanGuaranteedSets)
    std::fprintf(stderr, "sdfc: warning: --set %d: Vulkan guarantees only %d descriptor sets (0 to %d; maxBoundDescriptorSets), "
                         "so many devices cannot bind this one\n",
                 opt.vulkan.set, kVulkanGuaranteedSets, kVulkanGuaranteedSets - 1);
  if (a.has("--block")) {
    // Upper-case first, letters and digits only: no GLSL keyword or built-in starts that way, and
    // every name sdfc generates has an underscore or starts in lower case, so none can collide.
    const std::string name = a.get("--block");
    bool ok = !name.empty() && name.size() <= 64 && name[0] >= 'A' && name[0] <= 'Z' &&
              std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }) &&
              name != "EmitVertex" && name != "EndPrimitive" && name != "EmitStreamVertex" && name != "EndStreamPrimitive";
    if (!ok)
      throw UsageError{"--block '" + name + "' is not allowed (an upper-case letter, then letters and digits, at most 64 in all)"};
    opt.vulkan.name = name;
  }
  opt.version_line = !a.has("--no-version");
  opt.vertex_shader = a.has("--vertex-shader");
  if (opt.vertex_shader && opt.target == Target::Shadertoy)
    throw UsageError{"--vertex-shader: Shadertoy draws its own full-screen quad, so there is none to write"};

  refuse_shared_outputs(a, {"--output", "--uniforms", "--spirv", "--spirv-vertex", "--vertex-shader", "--html", "--module"});

  const std::string path = a.positional[0];
  DiagnosticSink sink(path);
  Scene scene;
  if (!load_scene_file(path, sink, scene)) return report(sink);
  std::fputs(sink.format_all().c_str(), stderr);  // warnings
  CompileOutput out = compile_scene(scene, opt, base_name(path));

  if (a.has("--stats")) {
    std::fprintf(stderr, "%-14s %8s %8s %8s %8s\n", "pass", "nodes", "->", "shapes", "->");
    std::fprintf(stderr, "%-14s %8zu %8s %8zu %8s\n", "lowered", out.lowered.size(), "", out.lowered.shape_count(), "");
    for (const auto& s : out.stats)
      std::fprintf(stderr, "%-14s %8zu %8zu %8zu %8zu\n", s.pass.c_str(), s.nodes_before, s.nodes_after, s.shapes_before, s.shapes_after);
    std::fprintf(stderr, "Lipschitz bound of the scene: %s\n", shortest_double(scene_lipschitz(out.module)).c_str());
    std::fprintf(stderr, "bounds of the scene: %s\n", describe_bounds(scene_bounds(out.module)).c_str());
    bool cull = opt.cull && scene.render_settings.cull;
    CullPlan plan = cull ? plan_culling(out.module, opt.tables) : CullPlan{};
    std::size_t groups = 0, rows = 0;
    for (const auto& u : plan.unions) {
      groups += u.groups.size();
      for (const auto& t : u.tables) rows += t.end - t.begin;
    }
    std::string table_place;
    for (const auto& u : out.uniforms)
      if (u.role == "tables")
        table_place = " (texture " + std::to_string(kTableTextureWidth) + "x" +
                      std::to_string(u.default_value.size() / 4 / kTableTextureWidth) + ")";
    if (plan.tables() && table_place.empty()) table_place = " (const arrays)";
    std::fprintf(stderr, "culling: %s\n",
                 !cull ? "off"
                       : (std::to_string(plan.culled_unions()) + " unions culled through " + std::to_string(groups) +
                          " box tests, " + std::to_string(rows) + " children in " + std::to_string(plan.tables()) + " tables" +
                          table_place + "; " +
                          std::to_string(plan.culled_instances()) + " instances culled in groups")
                             .c_str());
  }
  if (a.has("--uniforms")) {
    std::string text = uniforms_json(out, opt, scene).dump(2) + "\n";
    write_file(a.get("--uniforms"), text.data(), text.size());
  }
  if (opt.vertex_shader) write_file(a.get("--vertex-shader"), out.vertex_glsl.data(), out.vertex_glsl.size());
  if (opt.spirv) write_file(a.get("--spirv"), out.spirv.data(), out.spirv.size() * sizeof(std::uint32_t));
  if (opt.spirv_vertex) write_file(a.get("--spirv-vertex"), out.vertex_spirv.data(), out.vertex_spirv.size() * sizeof(std::uint32_t));
  if (a.has("--html") || a.has("--module")) {
    // The web outputs are the WebGL2 full shader, whatever --target says, with the same culling
    // and table choices.
    CompileOptions web = opt;
    web.target = Target::Glsl300es;
    web.full_shader = true;
    web.spirv = web.spirv_vertex = false;
    web.vertex_shader = true;
    web.version_line = true;
    web.vulkan = {};
    CompileOutput es = compile_scene(scene, web, base_name(path));
    WebShaders shaders{es.glsl, es.vertex_glsl, uniforms_json(es, web, scene), base_name(path)};
    for (const char* option : {"--html", "--module"}) {
      if (!a.has(option)) continue;
      std::string text = std::string(option) == "--html" ? html_page(shaders) : es_module(shaders);
      write_file(a.get(option), text.data(), text.size());
    }
  }
  if (a.has("--output")) {
    write_file(a.get("--output"), out.glsl.data(), out.glsl.size());
  }
  if (a.has("--dump-ir")) print_out(print_module(out.module));
  else if (!a.has("--output")) print_out(out.glsl);
  return kExitOk;
}

int cmd_eval(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--double", "--no-opt", "--no-cull", "--gradient", "--color"}, {});
  if (a.positional.size() != 4) throw UsageError{"eval takes a scene file and three coordinates"};
  if (a.has("--gradient") && a.has("--color")) throw UsageError{"eval takes --gradient or --color, not both"};
  double xyz[3];
  for (int i = 0; i < 3; ++i) {
    const std::string& s = a.positional[static_cast<std::size_t>(i + 1)];
    char* end = nullptr;
    xyz[i] = std::strtod(s.c_str(), &end);
    // A coordinate is a finite float (the interpreter in float and the shader see one): nan, inf and
    // magnitudes that do not round to a float (3.4028236e38, 1e39) are bad usage, as in a scene.
    if (s.empty() || *end != '\0' || !std::isfinite(xyz[i]) || std::fabs(xyz[i]) >= 0x1.ffffffp127)
      throw UsageError{"coordinate '" + s + "' is not a finite float (magnitude at most 3.4028235e38)"};
  }
  // The evaluator promises finite results (spec/tolerance.md); a NaN or infinite one is a bug in sdfc.
  auto not_finite = [&](double value, const char* what) {
    throw InternalError("the " + std::string(what) + " at (" + shortest_double(xyz[0]) + ", " + shortest_double(xyz[1]) +
                        ", " + shortest_double(xyz[2]) + ") is " + shortest_double(value) +
                        ", not a finite number (please report this with the scene file)");
  };
  DiagnosticSink sink(a.positional[0]);
  Scene scene;
  if (!load_scene_file(a.positional[0], sink, scene)) return report(sink);
  Module m = lower_scene(scene);
  if (!a.has("--no-opt")) m = optimize(m);
  const bool cull = !a.has("--no-cull") && scene.render_settings.cull;
  if (a.has("--gradient")) {
    // Exact gradient by dual numbers (double), with central differences beside it as a cross-check.
    Evaluator<Dual<double>> dual(m, {}, cull);
    Evaluator<double> plain(m, {}, cull);
    glm::dvec3 p(xyz[0], xyz[1], xyz[2]);
    DistanceGradient g = gradient_at(dual, p);
    glm::dvec3 fd = finite_difference_gradient(plain, p, 1e-6);
    if (!std::isfinite(g.distance)) not_finite(g.distance, "distance");
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(g.gradient[i])) not_finite(g.gradient[i], "gradient");
    std::printf("distance %s\ngradient %s %s %s\nfinite differences (h = 1e-6) %.9g %.9g %.9g\n",
                shortest_double(g.distance).c_str(), shortest_double(g.gradient.x).c_str(),
                shortest_double(g.gradient.y).c_str(), shortest_double(g.gradient.z).c_str(), fd.x, fd.y, fd.z);
    return kExitOk;
  }
  if (a.has("--color")) {
    // The colour function is written without culling (spec/nodes.md, "Colour"): so is this.
    auto print = [&](const auto& e, auto x, auto y, auto z) {
      const auto d = e.distance({x, y, z});
      if (!std::isfinite(double(d.v))) not_finite(double(d.v), "distance");
      // Each number as the shortest text that reads back to it in the evaluator's precision.
      auto text = [](auto v) { return std::is_same_v<decltype(v), float> ? glsl_float(float(v)) : shortest_double(double(v)); };
      std::printf("distance %s\ncolor %s %s %s\n", text(d.v).c_str(), text(d.c[0]).c_str(), text(d.c[1]).c_str(), text(d.c[2]).c_str());
    };
    if (a.has("--double")) print(Evaluator<Coloured<double>>(m, {}, false), xyz[0], xyz[1], xyz[2]);
    else print(Evaluator<Coloured<float>>(m, {}, false), float(xyz[0]), float(xyz[1]), float(xyz[2]));
    return kExitOk;
  }
  if (a.has("--double")) {
    Evaluator<double> e(m, {}, cull);
    double d = e.distance({xyz[0], xyz[1], xyz[2]});
    if (!std::isfinite(d)) not_finite(d, "distance (double)");
    std::printf("%s\n", shortest_double(d).c_str());
  } else {
    Evaluator<float> e(m, {}, cull);
    float d = e.distance({static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2])});
    if (!std::isfinite(d)) not_finite(d, "distance (float)");
    std::printf("%.9g\n", static_cast<double>(d));
  }
  return kExitOk;
}


std::unique_ptr<gl::HeadlessContext> open_gl() {
  std::string why;
  auto ctx = gl::HeadlessContext::create(&why);
  if (!ctx) std::fprintf(stderr, "sdfc: cannot create a headless OpenGL context: %s\n", why.c_str());
  return ctx;
}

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
    overrides.resize(scene.params.size());
    if (world->settings().balls.param >= 0)
      overrides[static_cast<std::size_t>(world->settings().balls.param)] = world->positions_doubles();
    for (const auto& [param, p] : world->driven_params()) overrides[static_cast<std::size_t>(param)] = {p[0], p[1], p[2]};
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
    if (world && world->settings().balls.param >= 0) {
      const std::string u = param_uniform_name(world->positions_param());
      std::vector<float> pos = world->positions_floats();
      std::vector<float> groups = instance_groups_for(out.uniforms, world->positions_param(), pos);
      pos.resize(static_cast<std::size_t>(world->max_ball_count()) * 3, 0.0f);  // the whole array uniform
      gpu.set_uniform_values(u, pos);
      gpu.set_uniform_values(param_count_uniform_name(world->positions_param()), {static_cast<float>(world->ball_count())});
      if (!groups.empty()) gpu.set_uniform_values(param_groups_uniform_name(world->positions_param()), groups);
    }
    if (world)
      for (const auto& [param, p] : world->driven_params()) {
        // A bound param the optimizer removed has no uniform; nothing to set then.
        bool declared = false;
        for (const auto& u : out.uniforms) declared |= u.name == "u_" + scene.params[static_cast<std::size_t>(param)].name;
        if (declared)
          gpu.set_uniform_values("u_" + scene.params[static_cast<std::size_t>(param)].name,
                                 {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])});
      }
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

int cmd_catalogue(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {"--markdown"}, {});
  if (!a.positional.empty()) throw UsageError{"catalogue takes no arguments"};
  print_out(a.has("--markdown") ? catalogue_markdown() : catalogue_text());
  return kExitOk;
}

int cmd_schema(int argc, char** argv) {
  Args a = parse_args(argc, argv, 2, {}, {});
  if (!a.positional.empty()) throw UsageError{"schema takes no arguments"};
  print_out(scene_json_schema().dump(2) + "\n");
  return kExitOk;
}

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
     "                     its bounding box, how many unions are culled and how many children are in\n"
     "                     tables (to standard error)\n"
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
    "     for check and fuzz: a comparison outside the tolerance policy; for bench: an --examples\n"
    "     folder without the example scenes, or an --out folder that cannot be written\n"
    "  2  bad usage: unknown command or option, missing or malformed argument (e.g. an eval\n"
    "     coordinate that is not a finite float)\n"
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
