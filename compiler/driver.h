#pragma once
// The pipeline in one place: read → validate → lower → optimize → emit → glslang. The CLI, the tests
// and the benchmarks all go through here, so they exercise exactly what users run.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "glsl/emit.h"
#include "ir/ir.h"
#include "passes/pass.h"
#include "scene/scene.h"

namespace sdfc {

// A compile option this scene cannot take, known only once the scene is compiled (a vulkan450
// binding whose tables texture would land past kMaxVulkanBinding): the caller's choice, not the
// scene's fault nor sdfc's, so the CLI reports it as a usage error (exit 2).
class OptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CompileOptions {
  Target target = Target::Glsl410;
  bool optimize = true;
  bool full_shader = false;  // write the complete fragment shader instead of the snippet
  bool spirv = false;        // also produce SPIR-V of the full shader (vulkan450 only)
  RenderMode mode = RenderMode::Shaded;  // full shader: shaded, or the steps-per-pixel heat map
  bool cull = true;  // bounds culling and ray clipping (also off when the render block says "cull": false)
  bool tables = true;  // with culling: large groups of same-shaped union children as data
  TableData table_data = TableData::Texture;  // where tables live (Shadertoy: always constants)
  VulkanBlock vulkan;  // vulkan450: the params block's set, binding and name
  bool version_line = true;  // false: leave the #version line out (hosts such as three.js add their own)
  bool vertex_shader = false;  // also write the full-screen vertex shader for the target (not Shadertoy)
  bool spirv_vertex = false;   // also produce SPIR-V of that vertex shader (vulkan450 only)
};

struct CompileOutput {
  Module lowered;
  Module module;  // what the GLSL was emitted from (optimized unless --no-opt)
  std::vector<PassStats> stats;
  std::string glsl;
  std::vector<std::uint32_t> spirv;
  std::vector<UniformInfo> uniforms;
  double loop_iterations = 0;  // at most this many loop passes per call of sceneSDF (glsl/emit.h)
  // The pipeline's culling stage: the plan (groups, tables) of the module sceneSDF was written from
  // (`module` for a scene without colour), which the emitter wrote as code and an Evaluator walks
  // when given it; empty without culling. `sdfc compile --stats` reports it.
  CullPlan culling;
  std::string vertex_glsl;  // with CompileOptions::vertex_shader
  std::vector<std::uint32_t> vertex_spirv;  // with CompileOptions::spirv_vertex
};

// The vertex shader the full shader is drawn with on `target`: one triangle that covers the
// viewport, from gl_VertexID (gl_VertexIndex on Vulkan) alone, so the host draws 3 vertices with no
// vertex buffer (an empty vertex array object bound on OpenGL). glslang-validated by compile_scene.
std::string fullscreen_vertex_shader(Target target, bool version_line = true);

// Reads and validates a scene. Returns false with diagnostics in the sink on bad input.
bool load_scene_file(const std::string& path, DiagnosticSink& sink, Scene& scene);
bool load_scene_text(const std::string& bytes, DiagnosticSink& sink, Scene& scene);

// Compiles a validated scene. Throws InternalError when the compiler is at fault, including when
// glslang rejects generated code (the message names the GLSL line and the scene node behind it).
CompileOutput compile_scene(const Scene& scene, const CompileOptions& options, const std::string& source_name);

// Validates generated code with glslang, mapping a rejection back to the scene: `code` is a complete
// shader whose line i came from IR node code.owners[i].
void validate_generated(const GlslCode& code, Target target, const Module& m, std::vector<std::uint32_t>* spirv);

// What the uniforms JSON says beside the uniform list: whether the code defines
// `vec3 sceneColor(vec3 p)` ("has_color") and the render block's camera ("camera"; none when null).
struct UniformsJsonScene {
  bool has_color = false;
  const RenderSettings* render = nullptr;
};

// The uniform list for engine integration (--uniforms FILE; spec/scene-format.md, "The uniforms JSON").
// `lipschitz` is the scene's bound: an engine's own raymarcher should step distance / lipschitz.
// `bounds` is the scene's box (null sides where unbounded), for proxy geometry and engines' own culling.
// Every entry says whether the host must set it ("must_be_set": its declaration has no initializer,
// uniform_must_be_set); a groups entry gives the group size and padding rule its boxes follow
// (instance_group_boxes), the tables entry its texture unit (GL) or set and binding (Vulkan).
// For vulkan450, each member also gets its std140 "offset", "size" and (arrays) "array_stride" in
// bytes, and "block" its name, set, binding and "size" (`vulkan`: what compile was given).
nlohmann::json uniforms_json(const std::vector<UniformInfo>& uniforms, Target target, double lipschitz,
                             const Bounds& bounds = Bounds::unbounded(), const VulkanBlock& vulkan = {},
                             const UniformsJsonScene& scene = {});
// The same for a compile's output, as `sdfc compile --uniforms` writes it: the options' target and
// Vulkan block, the module's bound, box and colour, the scene's camera.
nlohmann::json uniforms_json(const CompileOutput& out, const CompileOptions& options, const Scene& scene);
// The box as JSON: {"min": [x, y, z], "max": [...], "growth": g} with null for an unbounded side,
// or {"empty": true}.
nlohmann::json bounds_json(const Bounds& b);

// The values of the groups uniform (sdfc_groups_PARAM) of a shader that culls the instances over
// `param`, for these active positions (x, y, z each); empty when the shader has no such uniform.
// Whoever sets an array param's positions sets this with them (spec/nodes.md, "Culled instances").
std::vector<float> instance_groups_for(const std::vector<UniformInfo>& uniforms, const std::string& param,
                                       const std::vector<float>& positions);

std::string base_name(const std::string& path);

}  // namespace sdfc
