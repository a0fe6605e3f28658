#pragma once
// IR → GLSL. The output is deterministic SSA-style code: one temporary per shape node and point,
// constants printed so they round-trip exactly, and only the helper functions the scene uses.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "glsl/targets.h"
#include "ir/ir.h"
#include "scene/render_settings.h"

namespace sdfc {

struct UniformInfo {
  std::string name;        // GLSL name, e.g. "u_radius"
  std::string type;        // "float", "vec3", "int", "vec2"
  std::size_t array_size;  // 0 for a scalar uniform
  std::string param;       // the scene param it carries ("" for renderer uniforms)
  std::string role;        // "param", "count" (active length of an array), "camera", "viewport"
  std::vector<double> default_value, min, max;
};

// Generated code as lines, each tagged with the IR node that produced it (kNoNode for scaffolding),
// so a glslang rejection can name the scene node behind the line.
struct GlslCode {
  std::vector<std::string> lines;
  std::vector<NodeId> owners;
  void add(std::string line, NodeId owner = kNoNode) {
    lines.push_back(std::move(line));
    owners.push_back(owner);
  }
  void append(const GlslCode& other);
  std::string text() const;
};

struct SceneGlsl {
  double lipschitz = 1.0;  // the scene's Lipschitz bound; the full shader's march steps d / lipschitz
  std::vector<UniformInfo> uniforms;
  GlslCode globals;   // const arrays
  GlslCode helpers;   // only the helpers used
  GlslCode function;  // float sceneSDF(vec3 p)
};

SceneGlsl emit_scene(const Module& m, Target target);

// Uniform declarations for the target: plain uniforms (with defaults on glsl410) or, for Vulkan, one
// std140 block at set 0, binding 0.
GlslCode declare_uniforms(const std::vector<UniformInfo>& uniforms, Target target);

// The snippet: a header comment, uniforms, helpers and sceneSDF, with no #version line.
GlslCode assemble_snippet(const SceneGlsl& s, Target target, const std::string& source_name);

// Heatmap: march steps per pixel instead of colour; HitMask: white where a ray hits, black elsewhere
// (how the tests compare the GL and CPU renderers' silhouettes). Geometry, for a float render target
// (the benchmarks' accuracy measurements): (octahedral-encoded normal x, y, hit distance t or -1 for
// a miss, march steps) per pixel; decode the normal with decode_octahedral_normal.
enum class RenderMode { Shaded, Heatmap, HitMask, Geometry };

// Inverts the Geometry mode's encoding of a unit normal (Cigolle et al.'s octahedral map: uniform
// precision over the sphere, unlike dropping z and recovering it from x and y).
std::array<double, 3> decode_octahedral_normal(double ex, double ey);

// A complete fragment shader: the snippet plus camera uniforms, the raymarcher with the scene's
// march settings, and code for exactly the effects its render block enables.
GlslCode assemble_full_shader(const SceneGlsl& s, Target target, const std::string& source_name,
                              const RenderSettings& render = {}, RenderMode mode = RenderMode::Shaded);

// The uniforms a full shader adds (camera and viewport), with defaults from the render block.
std::vector<UniformInfo> full_shader_uniforms(const RenderSettings& render = {});

// ---- The interface the per-kind GLSL implementations (glsl/kinds_glsl.cpp) write through.
class GlslWriter {
 public:
  GlslWriter(const Module& m, Target t);
  const Module& module() const { return module_; }
  const Node& node(NodeId id) const { return module_.node(id); }
  Target target() const { return target_; }

  std::string value(NodeId v);                           // an expression for a value node
  std::string shape(NodeId id, const std::string& p);    // the distance variable of a shape at point p
  std::string point(const std::string& expr, NodeId owner);  // declares a vec3 temporary
  std::string dist(const std::string& expr, NodeId owner);   // declares a float temporary
  std::string fresh(const std::string& prefix);
  void statement(const std::string& text, NodeId owner);
  void open_block(const std::string& header, NodeId owner);  // "for (...) {", new memo scope
  void close_block(NodeId owner);
  void use_helper(const std::string& name);
  std::string array_global(NodeId const_array);           // name of a const vec3 array

  SceneGlsl finish(NodeId root);

 private:
  const Module& module_;
  Target target_;
  std::map<std::string, int> counters_;
  std::vector<std::map<std::pair<NodeId, std::string>, std::string>> memo_;
  std::map<NodeId, std::string> value_names_;
  std::set<std::string> helpers_;
  std::set<int> uniform_params_;
  std::set<int> count_params_;
  std::map<NodeId, std::string> arrays_;
  GlslCode prelude_, body_, globals_;
  int indent_ = 1;
};

// The GLSL names of a param's uniform and of an array param's active-length uniform.
std::string uniform_name(const Param& p);
std::string uniform_count_name(const Param& p);

// Per-kind GLSL: appends the code for shape node `id` at point `p`, returns its distance variable.
std::string emit_shape_kind(GlslWriter& w, NodeId id, const std::string& p);
// The source of a helper and the helpers it calls (which come first in the output).
struct HelperSource {
  std::string name;
  std::vector<std::string> deps;
  std::string code;
};
const std::vector<HelperSource>& helper_sources();

}  // namespace sdfc
