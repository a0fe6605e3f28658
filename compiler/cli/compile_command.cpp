// sdfc compile: a scene to GLSL (and SPIR-V, the uniforms JSON, the web page and module).
#include "cli/commands.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "driver.h"
#include "passes/culling.h"
#include "support/float_format.h"
#include "web/web_export.h"

#include "cli/cli_args.h"

namespace sdfc::cli {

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
    // Each node that raises a factor above 1, where it is divided out, and whether it reaches the
    // root (an iterate's copies share their node's pointer: one line each).
    std::set<std::string> factor_lines;
    for (const FactorSite& site : factor_sites(out.module)) {
      std::string line = "  " + out.module.provenance(site.node) + " (" + kind_info(out.module.node(site.node).kind()).op +
                         "): " + shortest_double(site.factor);
      std::set<std::string> at;
      for (NodeId d : site.divided_at) at.insert(out.module.provenance(d));
      std::string where;
      for (const auto& p : at) where += (where.empty() ? "" : ", ") + p;
      if (!where.empty()) line += ", divided at " + where;
      if (site.reaches_root) line += std::string(where.empty() ? ", " : "; ") + "reaches the root";
      factor_lines.insert(line);
    }
    if (!factor_lines.empty()) std::fprintf(stderr, "Lipschitz factors above 1:\n");
    for (const auto& line : factor_lines) std::fprintf(stderr, "%s\n", line.c_str());
    std::fprintf(stderr, "bounds of the scene: %s\n", describe_bounds(scene_bounds(out.module)).c_str());
    const bool cull = opt.cull && scene.render_settings.cull;
    const CullPlan& plan = out.culling;  // the compile's own plan stage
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

}  // namespace sdfc::cli
