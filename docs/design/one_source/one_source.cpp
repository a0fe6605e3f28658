// The one-source prototype (issue 27; docs/design/one-source-bodies.md): the CPU bodies of sphere,
// box, capped_cone and octahedron traced into GLSL by onesource::Expr, in two forms (expr.h):
// "paths" (compiler/eval/kinds_cpu.h's bodies unchanged) and "structured" (select.h's edited
// copies). Prints, for each kind and form next to the hand-written helper: size of the GLSL, whether
// the structured copies equal the originals on the CPU, and on the project's llvmpipe path the
// shader's values bit for bit, its time on N points and the differential check's verdict.
// Usage: one_source OUT_DIR [points] [--check-only]   (build.sh builds and runs it)
#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <regex>

#include "check/sample_points.h"
#include "driver.h"
#include "gl/context.h"
#include "gl/distance_evaluator.h"
#include "gl/shader_check.h"
#include "select.h"

using onesource::Expr;
using sdfc::cpu::V3;

namespace {

V3<Expr> vec_param(const std::string& n) { return {Expr::named(n + ".x"), Expr::named(n + ".y"), Expr::named(n + ".z")}; }
Expr param(const std::string& n) { return Expr::named(n); }

struct Kind {
  std::string helper;     // the hand-written helper's name, and the generated function's
  std::string signature;  // the hand-written helper's first line, without " {"
  std::string scene;      // a scene of the kind alone (city.json's sizes)
  std::function<Expr()> paths, structured;
  // The structured copy against the original on float, double and Dual<double>, at p.
  std::function<bool(const glm::dvec3&)> same_on_cpu;
  // The original (false) or the structured copy (true) in float at p: what the CPU evaluator pays.
  std::function<float(bool, const V3<float>&)> cpu_float;
};

template <typename T> V3<T> v3(const glm::dvec3& p) { return {T(p.x), T(p.y), T(p.z)}; }
template <typename T> bool same_bits(T a, T b) {
  if constexpr (std::is_same_v<T, float>) return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
  else if constexpr (std::is_same_v<T, double>) return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
  else return same_bits(a.v, b.v) && same_bits(a.d[0], b.d[0]) && same_bits(a.d[1], b.d[1]) && same_bits(a.d[2], b.d[2]);
}
// f(original, copy) for each type the CPU evaluator runs on.
template <typename F> bool on_each_type(const glm::dvec3& p, F f) {
  return f(v3<float>(p), float{}) && f(v3<double>(p), double{}) && f(v3<sdfc::Dual<double>>(p), sdfc::Dual<double>{});
}

std::vector<Kind> kinds() {
  namespace cpu = sdfc::cpu;
  namespace st = onesource::structured;
  std::vector<Kind> k;
  k.push_back({"sdfc_sphere", "float sdfc_sphere(vec3 p, float r)", R"({"version":1,"root":{"op":"sphere","radius":0.6}})",
               [] { return cpu::sphere(vec_param("p"), param("r")); }, [] { return st::sphere(vec_param("p"), param("r")); },
               [](const glm::dvec3& p) {
                 return on_each_type(p, [](auto q, auto t) { using T = decltype(t); return same_bits(cpu::sphere(q, T(0.6)), st::sphere(q, T(0.6))); });
               },
               [](bool st_, const V3<float>& q) { return st_ ? st::sphere(q, 0.6f) : cpu::sphere(q, 0.6f); }});
  k.push_back({"sdfc_box", "float sdfc_box(vec3 p, vec3 b)", R"({"version":1,"root":{"op":"box","half_size":[0.4,0.5,0.3]}})",
               [] { return cpu::box(vec_param("p"), vec_param("b")); }, [] { return st::box(vec_param("p"), vec_param("b")); },
               [](const glm::dvec3& p) {
                 return on_each_type(p, [](auto q, auto t) {
                   using T = decltype(t);
                   V3<T> b(T(0.4), T(0.5), T(0.3));
                   return same_bits(cpu::box(q, b), st::box(q, b));
                 });
               },
               [](bool st_, const V3<float>& q) { V3<float> b(0.4f, 0.5f, 0.3f); return st_ ? st::box(q, b) : cpu::box(q, b); }});
  k.push_back({"sdfc_capped_cone", "float sdfc_capped_cone(vec3 p, float h, float r1, float r2)",
               R"({"version":1,"root":{"op":"capped_cone","half_height":0.893,"bottom_radius":1.026,"top_radius":0.112}})",
               [] { return cpu::capped_cone(vec_param("p"), param("h"), param("r1"), param("r2")); },
               [] { return st::capped_cone(vec_param("p"), param("h"), param("r1"), param("r2")); },
               [](const glm::dvec3& p) {
                 return on_each_type(p, [](auto q, auto t) {
                   using T = decltype(t);
                   return same_bits(cpu::capped_cone(q, T(0.893), T(1.026), T(0.112)), st::capped_cone(q, T(0.893), T(1.026), T(0.112)));
                 });
               },
               [](bool st_, const V3<float>& q) { return st_ ? st::capped_cone(q, 0.893f, 1.026f, 0.112f) : cpu::capped_cone(q, 0.893f, 1.026f, 0.112f); }});
  k.push_back({"sdfc_octahedron", "float sdfc_octahedron(vec3 p, float s)", R"({"version":1,"root":{"op":"octahedron","size":0.903}})",
               [] { return cpu::octahedron(vec_param("p"), param("s")); }, [] { return st::octahedron(vec_param("p"), param("s")); },
               [](const glm::dvec3& p) {
                 return on_each_type(p, [](auto q, auto t) { using T = decltype(t); return same_bits(cpu::octahedron(q, T(0.903)), st::octahedron(q, T(0.903))); });
               },
               [](bool st_, const V3<float>& q) { return st_ ? st::octahedron(q, 0.903f) : cpu::octahedron(q, 0.903f); }});
  return k;
}

std::string indent(int depth) { return std::string(static_cast<std::size_t>(2 * depth), ' '); }

std::string structured_glsl(const Kind& k) {
  onesource::Recorder r;
  onesource::rec = &r;
  const Expr result = k.structured();
  std::string out = k.signature + " {\n";
  for (const auto& l : r.lines) out += indent(l.depth) + l.text + "\n";
  return out + "  return " + result.s + ";\n}\n";
}

// One run per combination of answers (depth first, "true" first), merged into an if/else tree.
void emit_tree(const std::vector<const onesource::Recorder*>& runs, std::size_t k, int depth, std::string& out) {
  const onesource::Recorder& first = *runs[0];
  for (const auto& l : first.lines)
    if (l.decisions == k) out += indent(depth) + l.text + "\n";
  if (first.taken.size() == k) {
    out += indent(depth) + "return " + first.result + ";\n";
    return;
  }
  std::vector<const onesource::Recorder*> yes, no;
  for (const auto* r : runs) (r->taken[k] ? yes : no).push_back(r);
  out += indent(depth) + "if (" + first.conditions[k] + ") {\n";
  emit_tree(yes, k + 1, depth + 1, out);
  out += indent(depth) + "} else {\n";
  emit_tree(no, k + 1, depth + 1, out);
  out += indent(depth) + "}\n";
}

std::string paths_glsl(const Kind& k, std::size_t& path_count) {
  std::vector<std::unique_ptr<onesource::Recorder>> runs;
  std::vector<bool> forced;
  for (;;) {
    auto r = std::make_unique<onesource::Recorder>();
    r->mode = onesource::Mode::Paths;
    r->forced = forced;
    onesource::rec = r.get();
    r->result = k.paths().s;
    std::vector<bool> taken = r->taken;
    runs.push_back(std::move(r));
    std::size_t j = taken.size();
    while (j > 0 && !taken[j - 1]) --j;
    if (j == 0) break;
    forced.assign(taken.begin(), taken.begin() + static_cast<std::ptrdiff_t>(j - 1));
    forced.push_back(false);
  }
  path_count = runs.size();
  std::vector<const onesource::Recorder*> all;
  for (const auto& r : runs) all.push_back(r.get());
  std::string out = k.signature + " {\n";
  emit_tree(all, 0, 1, out);
  return out + "}\n";
}

// The hand-written helper as the compiler emits it (helper_sources(), comments dropped).
std::string hand_glsl(const std::string& name) {
  for (const auto& h : sdfc::helper_sources())
    if (h.name == name) return h.code + "\n";
  throw std::runtime_error("no helper " + name);
}

std::size_t count(const std::string& text, const std::regex& re) {
  return static_cast<std::size_t>(std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}
// Size of a GLSL function as written: code lines, operations (binary arithmetic, unary minus,
// built-in and helper calls; a vector operation counts once), declared temporaries, ifs, ternaries.
std::string size_row(const std::string& text) {
  std::string code;
  for (std::size_t a = 0; a < text.size();) {
    std::size_t e = text.find('\n', a);
    std::string line = text.substr(a, e - a);
    a = e == std::string::npos ? text.size() : e + 1;
    line = line.substr(0, line.find("//"));
    if (line.find_first_not_of(" {}") != std::string::npos) code += line + "\n";
  }
  static const std::regex lines_re("\n"), binary(R"( [-+*/] )"), unary(R"([(,=] -[a-z(])"),
      calls(R"(\b(min|max|clamp|abs|sqrt|length|dot|sdfc_length)\()"), temps(R"(\b(float|vec2|vec3) [a-z]\w* ?[=;])"),
      ifs(R"(\bif \()"), ternaries(R"( \? )");
  char row[160];
  std::snprintf(row, sizeof row, "%5zu %5zu %5zu %4zu %4zu", count(code, lines_re), count(code, binary) + count(code, unary) + count(code, calls),
                count(code, temps), count(code, ifs), count(code, ternaries));
  return row;
}

// `glsl` with the helper `name`'s definition (one function, or two overloads) replaced by `body`.
std::string with_helper(std::string glsl, const std::string& name, const std::string& body) {
  const std::size_t start = glsl.find("float " + name + "(");
  const std::size_t end = glsl.find("\n}\n", start);
  if (start == std::string::npos || end == std::string::npos) throw std::runtime_error("helper not in shader: " + name);
  return glsl.replace(start, end + 3 - start, body);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: one_source OUT_DIR [points] [--check-only]\n");
    return 2;
  }
  const std::string out_dir = argv[1];
  const std::size_t n_points = argc > 2 ? std::stoul(argv[2]) : (1u << 20);
  const bool check_only = argc > 3 && std::strcmp(argv[3], "--check-only") == 0;
  std::string reason;
  auto ctx = sdfc::gl::HeadlessContext::create(&reason);
  if (!ctx) {
    std::fprintf(stderr, "no GL context: %s\n", reason.c_str());
    return 1;
  }
  std::printf("renderer: %s\n", ctx->renderer().c_str());
  if (!check_only) std::printf("\n%-17s %-10s %5s %5s %5s %4s %4s %5s\n", "kind", "form", "lines", "ops", "temps", "ifs", "?:", "paths");
  struct Variant {
    std::string form, text;
  };
  std::vector<std::pair<Kind, std::vector<Variant>>> all;
  for (const Kind& k : kinds()) {
    std::size_t paths = 0;
    std::vector<Variant> v = {{"hand", hand_glsl(k.helper)}, {"paths", paths_glsl(k, paths)}, {"structured", structured_glsl(k)}};
    for (const auto& x : v) {
      std::ofstream(out_dir + "/" + k.helper + "." + x.form + ".glsl") << x.text;
      if (!check_only)
        std::printf("%-17s %-10s %s %5s\n", k.helper.c_str(), x.form.c_str(), size_row(x.text).c_str(), x.form == "paths" ? std::to_string(paths).c_str() : "");
    }
    all.push_back({k, v});
    std::ofstream(out_dir + "/sdfc_length.dep") << hand_glsl("sdfc_length");  // what the hand bodies call
  }

  for (auto& [k, variants] : all) {
    sdfc::DiagnosticSink sink("prototype.json");
    sdfc::Scene scene;
    if (!sdfc::load_scene_text(k.scene, sink, scene)) throw std::runtime_error("bad scene for " + k.helper);
    const sdfc::CompileOutput compiled = sdfc::gl::compile_for_check(scene);
    const sdfc::PointSet pts = sdfc::check_points(compiled.module, n_points, 7);
    if (!check_only) {
      std::size_t cpu_same = 0;
      for (const auto& p : pts.points) cpu_same += k.same_on_cpu(p) ? 1 : 0;
      std::printf("\n%s: structured copy = original on the CPU (float, double, Dual<double>) at %zu of %zu points (%zu far)\n",
                  k.helper.c_str(), cpu_same, pts.points.size(), pts.far);
      std::vector<V3<float>> cpts;
      for (const auto& p : pts.points) cpts.push_back(v3<float>(p));
      double cpu_ms[2] = {0, 0};
      for (int form = 0; form < 2; ++form) {
        std::vector<double> t;
        for (int round = 0; round < 5; ++round) {
          auto a = std::chrono::steady_clock::now();
          float sum = 0;
          for (const auto& q : cpts) sum += k.cpu_float(form == 1, q);
          t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
          volatile float keep = sum;
          (void)keep;
        }
        std::sort(t.begin(), t.end());
        cpu_ms[form] = t[2] * 1e3;
      }
      std::printf("  CPU float body, median of 5 over those points: original %.1f ms, structured copy %.1f ms\n", cpu_ms[0], cpu_ms[1]);
    } else {
      std::printf("\n%s:\n", k.helper.c_str());
    }
    std::vector<glm::vec3> fpts;
    for (const auto& p : pts.points) fpts.emplace_back(p);
    const sdfc::PointSet check_pts = sdfc::check_points(compiled.module, 40000, 3);
    std::vector<std::unique_ptr<sdfc::gl::DistanceEvaluator>> gpus;
    for (const auto& x : variants) {
      sdfc::CompileOutput c = compiled;
      if (x.form != "hand") c.glsl = with_helper(c.glsl, k.helper, x.text);
      const sdfc::gl::ShaderCheck verdict = sdfc::gl::check_compiled(*ctx, c, check_pts.points);
      std::printf("  %-10s differential check (40000 points): %s (shader outside %zu, float interpreter outside %zu)\n", x.form.c_str(),
                  verdict.ok() ? "pass" : "FAIL", verdict.shader.outside, verdict.float_interpreter.outside);
      if (!check_only) gpus.push_back(std::make_unique<sdfc::gl::DistanceEvaluator>(*ctx, c.glsl, c.uniforms));
    }
    if (check_only) continue;
    // The same points through a body that only returns p.x: what upload, draw and read-back cost alone.
    {
      sdfc::CompileOutput c = compiled;
      c.glsl = with_helper(c.glsl, k.helper, k.signature + " {\n  return p.x;\n}\n");
      gpus.push_back(std::make_unique<sdfc::gl::DistanceEvaluator>(*ctx, c.glsl, c.uniforms));
    }
    std::vector<std::vector<double>> times(gpus.size());
    std::vector<std::vector<float>> values(gpus.size());
    for (std::size_t i = 0; i < gpus.size(); ++i) values[i] = gpus[i]->evaluate(fpts);  // warm-up, and the values
    for (int round = 0; round < 9; ++round)  // interleaved, so that a busy moment of the machine hits every variant
      for (std::size_t i = 0; i < gpus.size(); ++i) {
        auto a = std::chrono::steady_clock::now();
        gpus[i]->evaluate(fpts);
        times[i].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      }
    for (std::size_t i = 0; i < gpus.size(); ++i) {
      std::sort(times[i].begin(), times[i].end());
      std::size_t differ = 0;
      for (std::size_t j = 0; j < values[i].size(); ++j) differ += same_bits(values[i][j], values[0][j]) ? 0 : 1;
      std::printf("  %-10s %zu points: %zu differ from hand in bits; median of 9: %.1f ms (min %.1f)\n",
                  i < variants.size() ? variants[i].form.c_str() : "p.x only", values[i].size(), i < variants.size() ? differ : 0,
                  times[i][4] * 1e3, times[i][0] * 1e3);
    }
  }
  return 0;
}
