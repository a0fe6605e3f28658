#include "driver.h"

#include <cmath>

#include "glsl/validate_glslang.h"

namespace sdfc {

std::string base_name(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool load_scene_text(const std::string& bytes, DiagnosticSink& sink, Scene& scene) {
  nlohmann::json doc;
  if (!read_scene_json(bytes, sink, doc)) return false;
  if (!validate_scene(doc, sink, scene)) return false;
  warn_from_ir(scene, sink);
  return true;
}

bool load_scene_file(const std::string& path, DiagnosticSink& sink, Scene& scene) {
  std::string bytes;
  if (!read_file_bytes(path, bytes, sink)) return false;
  return load_scene_text(bytes, sink, scene);
}

void validate_generated(const GlslCode& code, Target target, const Module& m, std::vector<std::uint32_t>* spirv) {
  GlslangResult r = glslang_check(code.text(), target, spirv);
  if (r.ok) return;
  std::string msg = "glslang rejected the generated " + std::string(target_name(target)) + " code";
  if (!r.errors.empty()) {
    const GlslangError& e = r.errors.front();
    if (e.line >= 1 && static_cast<std::size_t>(e.line) <= code.lines.size()) {
      std::size_t i = static_cast<std::size_t>(e.line) - 1;
      msg += " at line " + std::to_string(e.line) + " `" + code.lines[i].substr(code.lines[i].find_first_not_of(' ')) + "`";
      NodeId owner = code.owners[i];
      if (owner != kNoNode && owner < m.size() && !m.provenance(owner).empty())
        msg += ", generated for scene node " + m.file + ":" + m.provenance(owner);
    }
    msg += ": " + e.message;
  }
  throw InternalError(msg + " (please report this with the scene file)");
}

CompileOutput compile_scene(const Scene& scene, const CompileOptions& options, const std::string& source_name) {
  CompileOutput out;
  out.lowered = lower_scene(scene);
  out.module = options.optimize ? optimize(out.lowered, &out.stats) : out.lowered;
  RenderSettings render = scene.render_settings;
  render.cull = render.cull && options.cull;
  // sceneSDF of a scene with colour: its field without the colours, through the same pipeline, so
  // that colour nodes block no simplification (a translate of a colour of a translate still merges).
  const Module distance = uses_colour(out.module)
                              ? (options.optimize ? optimize(without_colour(out.lowered)) : without_colour(out.lowered))
                              : Module{};
  // The culling stage: planned once, here, of the module sceneSDF is written from; the emitter
  // writes it as code, and an Evaluator given it walks the same groups and tables (eval/eval.h).
  const Module& sdf_module = distance.root == kNoNode ? out.module : distance;
  if (render.cull) out.culling = plan_culling(sdf_module, options.tables);
  SceneGlsl parts = emit_scene(out.module, options.target, render.cull ? &out.culling : nullptr, options.table_data,
                               distance.root == kNoNode ? nullptr : &distance);
  parts.vulkan = options.vulkan;
  if (options.target == Target::Vulkan450)
    for (const auto& u : parts.uniforms)
      if (u.type == "sampler2D" && options.vulkan.texture_binding() > kMaxVulkanBinding)
        throw OptionError("--binding " + std::to_string(options.vulkan.binding) + ": this scene's union tables texture takes the binding after the params block, " +
                          std::to_string(options.vulkan.texture_binding()) + ", past the largest, " + std::to_string(kMaxVulkanBinding) +
                          "; give a binding of at most " + std::to_string(kMaxVulkanBinding - 1) + " (or --table-data const)");
  GlslCode full = assemble_full_shader(parts, options.target, source_name, render, options.mode);
  GlslCode snippet = assemble_snippet(parts, options.target, source_name);
  // Lines of sceneSDF name nodes of the module it was written from (emit_scene).
  const Module& emitted = distance.root == kNoNode ? out.module : distance;
  if (options.full_shader || options.spirv) validate_generated(full, options.target, emitted, options.spirv ? &out.spirv : nullptr);
  if (!options.full_shader) {
    // The snippet has no entry point: validate it inside a minimal harness.
    GlslCode harness;
    for (const auto& line : target_preamble(options.target)) harness.add(line);
    harness.append(snippet);
    if (options.target == Target::Shadertoy) {
      harness.add("void mainImage(out vec4 c, in vec2 f) { c = vec4(sceneSDF(vec3(f, 0.0))); }");
    } else {
      harness.add(target_frag_output(options.target, "sdfc_harness_color"));
      harness.add("void main() { sdfc_harness_color = vec4(sceneSDF(vec3(gl_FragCoord.xy, 0.0))); }");
    }
    validate_generated(harness, options.target, emitted, nullptr);
  }
  const GlslCode& chosen = options.full_shader ? full : snippet;
  out.glsl = chosen.text();
  // Validated with the #version line; without it the same code follows whatever line the host puts
  // first (three.js's RawShaderMaterial with glslVersion GLSL3 writes "#version 300 es").
  if (!options.version_line && out.glsl.rfind("#version", 0) == 0) out.glsl.erase(0, out.glsl.find('\n') + 1);
  if (options.vertex_shader || options.spirv_vertex) {
    if (options.target == Target::Shadertoy) throw InternalError("Shadertoy draws its own vertices: no vertex shader to write");
    std::string vs = fullscreen_vertex_shader(options.target);
    // The vertex stage's SPIR-V comes from the code validated here, as the fragment stage's does.
    GlslangResult r = glslang_check(vs, options.target, options.spirv_vertex ? &out.vertex_spirv : nullptr, ShaderStage::Vertex);
    if (!r.ok) throw InternalError("glslang rejected the generated vertex shader: " + r.log);
    out.vertex_glsl = options.version_line ? vs : fullscreen_vertex_shader(options.target, false);
  }
  out.uniforms = parts.uniforms;
  out.loop_iterations = parts.loop_iterations;
  if (options.full_shader)
    for (const auto& u : full_shader_uniforms(scene.render_settings)) out.uniforms.push_back(u);
  return out;
}

std::string fullscreen_vertex_shader(Target target, bool version_line) {
  std::string s;
  if (version_line) s += target_preamble(target).at(0) + "\n";
  if (target == Target::Glsl300es) s += "precision highp float;\nprecision highp int;\n";
  const char* index = target == Target::Vulkan450 ? "gl_VertexIndex" : "gl_VertexID";
  s += std::string("// Generated by sdfc " SDFC_VERSION " for ") + target_name(target) +
       ": the full-screen triangle the full shader is drawn with.\n"
       "// Draw 3 vertices with no vertex buffer; they cover clip space from (-1, -1) to (3, 3).\n"
       "void main() {\n"
       "  vec2 corner = vec2(float((" + index + " << 1) & 2), float(" + index + " & 2));\n"
       "  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);\n"
       "}\n";
  return s;
}

std::vector<float> instance_groups_for(const std::vector<UniformInfo>& uniforms, const std::string& param,
                                       const std::vector<float>& positions) {
  const UniformInfo* groups = nullptr;
  const UniformInfo* array = nullptr;
  for (const auto& u : uniforms) {
    if (u.param != param) continue;
    if (u.role == "groups") groups = &u;
    if (u.role == "param" && u.array_size) array = &u;
  }
  if (!groups || !array) return {};
  std::size_t size = instance_group_size(array->array_size), count = groups->array_size / 2;
  std::size_t active = std::min(positions.size() / 3, array->array_size);
  return instance_group_boxes(positions.data(), active, size, count);
}

nlohmann::json bounds_json(const Bounds& b) {
  using nlohmann::json;
  if (b.empty) return {{"empty", true}};
  auto side = [](const std::array<double, 3>& v) {
    json a = json::array();
    for (double d : v) a.push_back(std::isfinite(d) ? json(d) : json(nullptr));
    return a;
  };
  return {{"min", side(b.lo)}, {"max", side(b.hi)}, {"growth", b.growth}};
}

nlohmann::json uniforms_json(const std::vector<UniformInfo>& uniforms, Target target, double lipschitz, const Bounds& bounds,
                             const VulkanBlock& vulkan, const UniformsJsonScene& scene) {
  using nlohmann::json;
  json list = json::array();
  auto numbers = [](const std::vector<double>& v) {
    json a = json::array();
    for (double d : v) {
      if (std::isfinite(d)) a.push_back(d);
      else a.push_back(nullptr);  // JSON has no infinity: null means unbounded
    }
    return a;
  };
  for (const auto& u : uniforms) {
    json e = {{"name", u.name}, {"type", u.type}, {"role", u.role}};
    // From the code that writes the declaration (glsl/emit.h): no initializer, so the program
    // starts at zero (a sampler at unit 0) whatever "default" says.
    e["must_be_set"] = uniform_must_be_set(u, target);
    if (u.role == "tables") {
      // The union tables' texture (spec/nodes.md, "Union tables"): RGBA32F, nearest filtering,
      // one level, texels row by row from (0, 0); a sampler, so no default, range or param.
      const std::size_t texels = u.default_value.size() / 4;
      e["format"] = "rgba32f";
      e["width"] = kTableTextureWidth;
      e["height"] = texels / kTableTextureWidth;
      if (target == Target::Vulkan450) e["set"] = vulkan.set, e["binding"] = vulkan.texture_binding();
      // GL: the sampler has no binding qualifier (GLSL 4.10 and ES 3.00 take none), so it reads the
      // unit its uniform holds, 0 from link time until the host sets it with glUniform1i.
      if (target == Target::Glsl410 || target == Target::Glsl300es) e["unit"] = 0;
      json data = json::array();
      for (double v : u.default_value) data.push_back(static_cast<float>(v));
      e["texels"] = std::move(data);
      list.push_back(e);
      continue;
    }
    if (u.array_size) e["array_size"] = u.array_size;
    if (!u.param.empty()) e["param"] = u.param;
    if (u.role == "groups") {
      // The boxes over the positions of u.param (passes/culling.h, instance_group_boxes), as
      // instance_groups_for recomputes them: what a host that moves the instances must follow.
      for (const auto& a : uniforms)
        if (a.param == u.param && a.role == "param" && a.array_size) {
          e["group_size"] = instance_group_size(a.array_size);
          e["of"] = a.name;
        }
      e["group_padding"] = {
          {"scale", 1e-5},
          {"empty", 1e18},
          {"rule", "per group g (positions g * group_size to g * group_size + group_size - 1 of the active count) and "
                   "axis: lo and hi the least and greatest coordinate (of the default: as this JSON writes them); pad = scale * max(1, |lo|, |hi|); element 2g is "
                   "lo - pad and 2g + 1 is hi + pad, both in double, then rounded outward to float (the largest float "
                   "not above, the smallest not below); a group with no active position holds `empty` in every component"}};
    }
    if (u.array_size) {
      json positions = json::array();
      for (std::size_t i = 0; i + 2 < u.default_value.size(); i += 3)
        positions.push_back({u.default_value[i], u.default_value[i + 1], u.default_value[i + 2]});
      e["default"] = positions;
    } else if (u.default_value.size() == 1) {
      e["default"] = u.default_value[0];
    } else {
      e["default"] = numbers(u.default_value);
    }
    if (!u.min.empty()) e["min"] = u.min.size() == 1 ? json(numbers(u.min)[0]) : numbers(u.min);
    if (!u.max.empty()) e["max"] = u.max.size() == 1 ? json(numbers(u.max)[0]) : numbers(u.max);
    if (u.animate_rate != 0) e["animate"] = {{"rate", u.animate_rate}, {"mode", u.animate_bounce ? "bounce" : "wrap"}};
    list.push_back(e);
  }
  json doc = {{"target", target_name(target)}, {"lipschitz", lipschitz}, {"bounds", bounds_json(bounds)},
              {"has_color", scene.has_color}, {"uniforms", list}};
  if (scene.render) {
    // The render block's camera, for a host's own rays (the full shader's camera uniforms' defaults).
    const RenderSettings& r = *scene.render;
    doc["camera"] = {{"position", {r.camera_position[0], r.camera_position[1], r.camera_position[2]}},
                     {"target", {r.camera_target[0], r.camera_target[1], r.camera_target[2]}},
                     {"fov", r.fov},
                     {"up", {0, 1, 0}}};
  }
  if (target == Target::Vulkan450) {
    // std140 as the block declares it (glsl/emit.h), member for member: what a host writes where.
    std::vector<Std140Member> layout = std140_layout(uniforms);
    for (auto& e : doc["uniforms"])
      for (const auto& m : layout)
        if (e["name"] == m.name) {
          e["offset"] = m.offset;
          e["size"] = m.size;
          if (m.array_stride) e["array_stride"] = m.array_stride;
        }
    doc["block"] = {{"name", vulkan.name}, {"layout", "std140"}, {"set", vulkan.set}, {"binding", vulkan.binding},
                    {"size", std140_block_size(layout)}};
  }
  if (target == Target::Shadertoy)
    doc["note"] = "Shadertoy sets no custom uniforms: these are constants in the code (sdfc_resolution is iResolution.xy)";
  return doc;
}

nlohmann::json uniforms_json(const CompileOutput& out, const CompileOptions& options, const Scene& scene) {
  // sceneColor is written exactly when the module has colour (emit_scene).
  return uniforms_json(out.uniforms, options.target, scene_lipschitz(out.module), scene_bounds(out.module), options.vulkan,
                       {uses_colour(out.module), &scene.render_settings});
}

}  // namespace sdfc
