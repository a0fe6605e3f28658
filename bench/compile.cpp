// Section 4: compile time against graph size. Generated scenes of 10 to 100,000 nodes through every
// phase of the pipeline (read and validate, lower, optimize, emit, glslang), medians of repeated
// runs; the time per IR node as a ratio against the 1,000-node scene measured in the same run.
#include <cstdio>
#include <sstream>

#include "driver.h"
#include "sections.h"

namespace sdfc::bench {

namespace {

using Clock = std::chrono::steady_clock;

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
      // Every radius distinct (up to 12,500 groups of 8: steps of 1e-6 stay distinct in float), so
      // the IR grows with the scene at every size and per-node ratios compare like with like.
      char radius[32];
      std::snprintf(radius, sizeof radius, "%.7f", 0.1 + 1e-6 * static_cast<double>(i * 8 + static_cast<std::size_t>(j)));
      prim.replace(prim.find('R'), 1, radius);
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

}  // namespace

SectionReport run_compile(const BenchOptions& o, std::ostream& progress) {
  std::vector<std::size_t> sizes = {10, 100, 1000, 10000, 100000};
  if (o.quick) sizes.pop_back();
  const char* phases[] = {"read_validate", "lower", "optimize", "emit", "glslang", "total"};
  Progress p(progress, "compile", static_cast<int>(sizes.size()));
  std::vector<std::string> header = {"nodes", "ir_nodes", "runs"};
  for (const char* ph : phases) header.push_back(std::string(ph) + "_ms");
  header.push_back("per_ir_node_vs_1000");
  CsvWriter csv(o.out_dir + "/compile.csv", header);
  std::ostringstream md;
  md << "Milliseconds per phase (medians), glsl410 snippet; the last column is the time per IR node over the 1,000-node "
        "scene's (nodes of the optimized IR; 1.00x: linear).\n\n| nodes | IR nodes | read+validate | lower | optimize | emit | glslang | total | per IR node vs 1,000 |\n"
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  double base_per_node = 0;
  for (std::size_t n : sizes) {
    p.step(std::to_string(n) + " nodes");
    std::string text = make_scene(n);
    int runs = n >= 100000 ? 3 : n >= 10000 ? 5 : o.quick ? 7 : 15;
    std::vector<std::vector<double>> t(6);
    std::size_t ir_nodes = 0;
    for (int r = 0; r < runs; ++r) {
      auto t0 = Clock::now();
      DiagnosticSink sink("bench.json");
      Scene scene;
      if (!load_scene_text(text, sink, scene)) throw std::runtime_error("internal error: a generated bench scene does not load:\n" + sink.format_all());
      auto t1 = Clock::now();
      Module m = lower_scene(scene);
      auto t2 = Clock::now();
      Module opt = optimize(m);
      auto t3 = Clock::now();
      SceneGlsl parts = emit_scene(opt, Target::Glsl410);
      GlslCode snippet = assemble_snippet(parts, Target::Glsl410, "bench.json");
      GlslCode harness;
      for (const auto& l : target_preamble(Target::Glsl410)) harness.add(l);
      harness.append(snippet);
      harness.add(target_frag_output(Target::Glsl410, "c"));
      harness.add("void main() { c = vec4(sceneSDF(vec3(0.0))); }");
      auto t4 = Clock::now();
      validate_generated(harness, Target::Glsl410, opt, nullptr);
      auto t5 = Clock::now();
      ir_nodes = opt.size();
      t[0].push_back(ms(t1 - t0));
      t[1].push_back(ms(t2 - t1));
      t[2].push_back(ms(t3 - t2));
      t[3].push_back(ms(t4 - t3));
      t[4].push_back(ms(t5 - t4));
      t[5].push_back(ms(t5 - t0));
    }
    double per_node = summarize(t[5]).median / static_cast<double>(ir_nodes);
    if (n == 1000) base_per_node = per_node;
    std::vector<std::string> cells = {std::to_string(n), std::to_string(ir_nodes), std::to_string(runs)};
    md << "| " << n << " | " << ir_nodes;
    for (auto& v : t) {
      cells.push_back(num(summarize(v).median));
      md << " | " << num(summarize(v).median, 4);
    }
    std::string ratio = base_per_node > 0 ? num(per_node / base_per_node, 3) : "";
    cells.push_back(ratio);
    csv.row(cells);
    md << " | " << (ratio.empty() ? "" : ratio + "x") << " |\n";
    p.done(num(summarize(t[5]).median, 4) + " ms");
  }
  return {md.str() + "\n", {}};
}

}  // namespace sdfc::bench
