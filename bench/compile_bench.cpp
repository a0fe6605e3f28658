// Compile time against graph size: generated scenes of 10 to 100,000 nodes through every phase of
// the pipeline (parse, validate, lower, optimize, emit, glslang), medians of repeated runs.
// Not a test: run `build/sdfc_bench_compile [--quick]` and read the table (docs/benchmarks.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "driver.h"
#include "glsl/validate_glslang.h"

using namespace sdfc;
using Clock = std::chrono::steady_clock;

namespace {

// A scene of about `n` nodes: groups of 8 translated primitives of varied kinds, blended and
// nested in unions, so every layer sees realistic work (hash-consing finds few duplicates).
std::string make_scene(std::size_t n) {
  std::string s = R"({"version": 1, "root": {"op": "union", "children": [)";
  static const char* prims[] = {R"({"op": "sphere", "radius": R})", R"({"op": "box", "half_size": [R, 0.2, 0.3]})",
                                R"({"op": "torus", "major_radius": R, "minor_radius": 0.05})",
                                R"({"op": "capsule", "radius": R})"};
  std::size_t nodes = 1, i = 0;
  while (nodes < n) {
    if (i) s += ",";
    s += R"({"op": "smooth_union", "k": 0.1, "children": [)";
    ++nodes;
    for (int j = 0; j < 8 && nodes < n; ++j) {
      std::string prim = prims[(i + static_cast<std::size_t>(j)) % 4];
      prim.replace(prim.find('R'), 1, std::to_string(0.1 + 0.001 * static_cast<double>(i % 100) + 0.0001 * j));
      if (j) s += ",";
      s += R"({"op": "translate", "offset": [)" + std::to_string(static_cast<double>(i) * 0.7) + ", " +
           std::to_string(j * 0.3) + R"(, 0], "child": )" + prim + "}";
      nodes += 2;
    }
    s += "]}";
    ++i;
  }
  return s + "]}}";
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::vector<std::size_t> sizes = {10, 100, 1000, 10000, 100000};
  if (quick) sizes.pop_back();
  std::string file_text;
  if (argc > 2 && std::strcmp(argv[1], "--file") == 0) {
    // Time one given scene instead of the generated ones.
    DiagnosticSink sink(argv[2]);
    if (!read_file_bytes(argv[2], file_text, sink)) return 1;
    sizes = {0};
  }
  const char* phases[] = {"read+validate", "lower", "optimize", "emit", "glslang", "total"};
  std::printf("compile time by phase, median of repeats, milliseconds (glsl410 snippet)\n");
  std::printf("%8s %8s %6s", "nodes", "IR", "runs");
  for (const char* p : phases) std::printf(" %13s", p);
  std::printf(" %12s\n", "total/node");
  double base_per_node = 0;
  for (std::size_t n : sizes) {
    std::string text = n ? make_scene(n) : file_text;
    int runs = n >= 100000 ? 3 : n >= 10000 ? 5 : 15;
    std::vector<std::vector<double>> t(6);
    std::size_t ir_nodes = 0;
    for (int r = 0; r < runs; ++r) {
      auto t0 = Clock::now();
      DiagnosticSink sink("bench.json");
      Scene scene;
      if (!load_scene_text(text, sink, scene)) {
        std::fprintf(stderr, "%s", sink.format_all().c_str());
        return 1;
      }
      auto t1 = Clock::now();
      Module m = lower_scene(scene);
      auto t2 = Clock::now();
      Module o = optimize(m);
      auto t3 = Clock::now();
      SceneGlsl parts = emit_scene(o, Target::Glsl410);
      GlslCode snippet = assemble_snippet(parts, Target::Glsl410, "bench.json");
      GlslCode harness;
      for (const auto& l : target_preamble(Target::Glsl410)) harness.add(l);
      harness.append(snippet);
      harness.add(target_frag_output(Target::Glsl410, "c"));
      harness.add("void main() { c = vec4(sceneSDF(vec3(0.0))); }");
      auto t4 = Clock::now();
      validate_generated(harness, Target::Glsl410, o, nullptr);
      auto t5 = Clock::now();
      ir_nodes = o.size();
      t[0].push_back(ms(t1 - t0));
      t[1].push_back(ms(t2 - t1));
      t[2].push_back(ms(t3 - t2));
      t[3].push_back(ms(t4 - t3));
      t[4].push_back(ms(t5 - t4));
      t[5].push_back(ms(t5 - t0));
    }
    std::printf("%8zu %8zu %6d", n, ir_nodes, runs);
    for (auto& v : t) std::printf(" %13.2f", median(v));
    double per_node = median(t[5]) / static_cast<double>(std::max<std::size_t>(n, 1));
    if (n == 1000) base_per_node = per_node;
    std::printf(" %9.4f ms", per_node);
    if (base_per_node > 0) std::printf(" (%.2fx of 1000-node)", per_node / base_per_node);
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
