#pragma once
// IR → GLSL. The output is deterministic SSA-style code: one temporary per shape node and point,
// constants printed so they round-trip exactly, and only the helper functions the scene uses.
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "glsl/targets.h"
#include "ir/ir.h"
#include "passes/culling.h"
#include "scene/render_settings.h"
#include "support/task.h"

namespace sdfc {

struct UniformInfo {
  std::string name;        // GLSL name, e.g. "u_radius", "sdfc_count_balls", "sdfc_camera_fov"
  std::string type;        // "float", "vec3", "int", "vec2"
  std::size_t array_size;  // 0 for a scalar uniform
  std::string param;       // the scene param it carries ("" for renderer uniforms)
  std::string role;        // "param", "count" (active length of an array), "camera", "viewport"
  std::vector<double> default_value, min, max;
  double animate_rate = 0;     // a param animated by time (Param::value_at); 0: not animated
  bool animate_bounce = false;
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

// Where union tables (passes/culling.h) keep their rows and hierarchy boxes: in one RGBA32F texture,
// sdfc_tables, that whoever draws the shader uploads from its uniform entry (the default: reads cost
// the same at any table size, and no driver limit on constant data applies); or in const arrays in
// the code (self-contained; the only choice for Shadertoy, which takes no textures of ours). Mesa's
// llvmpipe keeps const arrays as uniforms only up to its 4,096-vec4 limit and indexes larger ones by
// a chain of selects per read: the 1,000-object city drew 8x slower per object than the 600-object
// one that fit (docs/benchmarks.md, section 6).
enum class TableData { Texture, Constants };
// The texture's layout (spec/nodes.md, "Union tables"): texel i at (i % 1024, i / 1024), rows of
// 1024 texels (under every target's least maximum texture size, 2048 for GLSL ES 3.00), the last
// row padded with zeros.
inline constexpr std::size_t kTableTextureWidth = 1024;
inline constexpr const char* kTableTextureUniform = "sdfc_tables";
// Vulkan: the texture is a combined image sampler beside the params block, at the next binding
// (1 with the defaults).
inline constexpr int kTableTextureBinding = 1;

// Where vulkan450's uniforms live (--set, --binding, --block): one std140 block; the tables'
// texture takes the binding after it, in the same set.
// glslang's limits, which the SPIR-V it writes keeps (TQualifier's layoutSetEnd 63 and
// layoutBindingEnd 65535 are "too large"): a set from 0 to 62, a binding from 0 to 65534. Vulkan
// itself guarantees only 4 sets (maxBoundDescriptorSets), so `--set` above 3 is valid code that many
// devices cannot bind: the CLI warns.
inline constexpr int kMaxVulkanSet = 62;
inline constexpr int kMaxVulkanBinding = 65534;
inline constexpr int kVulkanGuaranteedSets = 4;
struct VulkanBlock {
  int set = 0;
  int binding = 0;
  std::string name = "SdfcParams";
  int texture_binding() const { return binding + 1; }
};

// The std140 layout of the vulkan450 block, member by member in declaration order (every uniform
// but the sampler): base alignment and size per GLSL 4.50's std140 rules; arrays of any element
// have a stride rounded up to 16.
struct Std140Member {
  std::string name;
  std::size_t offset = 0, size = 0;
  std::size_t array_stride = 0;  // 0 for a non-array member
};
std::vector<Std140Member> std140_layout(const std::vector<UniformInfo>& uniforms);
// The block's size: the end of its last member rounded up to 16 (its base alignment), which is what
// a host allocates.
std::size_t std140_block_size(const std::vector<Std140Member>& members);

struct SceneGlsl {
  double lipschitz = 1.0;  // the scene's Lipschitz bound; the full shader's march steps d / lipschitz
  // The field has divide nodes (spec/nodes.md, "Local Lipschitz factors"): near a divided part its
  // values are the part's over its factor, so ambient occlusion reads value / |gradient| (full_shader.cpp).
  bool divided = false;
  Bounds bounds;           // the scene's box (passes/bounds.cpp); the full shader clips rays to it
  bool cull = true;        // emitted with culling (and so with ray clipping in the full shader)
  double loop_iterations = 0;  // at most this many loop passes per call of sceneSDF (loop_iterations)
  std::vector<UniformInfo> uniforms;
  GlslCode globals;   // const arrays
  GlslCode helpers;   // only the helpers used
  GlslCode function;  // float sceneSDF(vec3 p)
  GlslCode colour_function;  // vec3 sceneColor(vec3 p), for scenes with colour only (else empty)
  VulkanBlock vulkan;  // where vulkan450's uniforms are bound (the compile options' choice)
};

// An upper bound on the loop passes (each test of a loop's condition) one call of sceneSDF, emitted
// from `m` with `plan` (null: without culling), runs (glsl/loop_bound.cpp). Mesa's llvmpipe stops
// every loop of an invocation after 65,535 passes in all (kLlvmpipeLoopLimit).
double loop_iterations(const Module& m, const CullPlan* plan);
constexpr double kLlvmpipeLoopLimit = 65535;

// With `cull`, large unions test their children's boxes before evaluating them (passes/culling.h).
// With `tables` too, large groups of same-shaped union children become data (passes/culling.h).
// `table_data` says where tables live; Shadertoy always gets Constants.
// A module with colour also gets sceneColor; its sceneSDF is written from `distance` when given (the
// driver's: the lowered IR without colours, optimized, which is what the scene without colour
// compiles to), else from `m` with its colours stripped.
SceneGlsl emit_scene(const Module& m, Target target, bool cull = true, bool tables = true,
                     TableData table_data = TableData::Texture, const Module* distance = nullptr);
// The same from a culling plan made beforehand (the driver's plan stage, CompileOutput::culling), of
// the module sceneSDF is written from (`distance` when given, else `m` without its colours); null:
// without culling. The emitter reads the plan as data and plans nothing itself.
SceneGlsl emit_scene(const Module& m, Target target, const CullPlan* plan, TableData table_data = TableData::Texture,
                     const Module* distance = nullptr);
// The module sceneSDF is written from: `m` itself without colour, else `distance` when given, else
// `stripped`, filled with `m` without its colours.
const Module& distance_module(const Module& m, const Module* distance, Module& stripped);

// Uniform declarations for the target: plain uniforms (with defaults on glsl410) or, for Vulkan, one
// std140 block where `vulkan` says (set 0, binding 0 by default).
GlslCode declare_uniforms(const std::vector<UniformInfo>& uniforms, Target target, const VulkanBlock& vulkan = {});
// The initializer (" = VALUE") declare_uniforms gives `u` on `target`, "" where it gives none (arrays,
// samplers, every uniform on glsl300es and vulkan450); such a uniform starts at zero, not at its
// default, and must be set by the host (uniform_must_be_set; the uniforms JSON's "must_be_set").
// Shadertoy's values are constants in the code: nothing to set there.
std::string uniform_initializer(const UniformInfo& u, Target target);
bool uniform_must_be_set(const UniformInfo& u, Target target);

// The snippet: a header comment, uniforms, helpers and sceneSDF, with no #version line.
GlslCode assemble_snippet(const SceneGlsl& s, Target target, const std::string& source_name);

// Heatmap: march steps per pixel instead of colour; HitMask: white where a ray hits, black elsewhere
// (how the tests compare the GL and CPU renderers' silhouettes). Geometry, for float render targets
// (the benchmarks' accuracy measurements, the march tests): at location 0 (octahedral-encoded normal
// x, y, hit distance t or -1 for a miss, march steps) per pixel, decode the normal with
// decode_octahedral_normal; at location 1 (not on Shadertoy, which has one output) the lit shading's
// shadow rays (evaluations on them, rays traced, the sum of their results, 0), all 0 without shadows.
enum class RenderMode { Shaded, Heatmap, HitMask, Geometry };

// Inverts the Geometry mode's encoding of a unit normal (Cigolle et al.'s octahedral map: uniform
// precision over the sphere, unlike dropping z and recovering it from x and y).
std::array<double, 3> decode_octahedral_normal(double ex, double ey);

// A complete fragment shader: the snippet plus camera uniforms, the raymarcher with the scene's
// march settings, and code for exactly the effects its render block enables.
GlslCode assemble_full_shader(const SceneGlsl& s, Target target, const std::string& source_name,
                              const RenderSettings& render = {}, RenderMode mode = RenderMode::Shaded);

// One side of the box rays are clipped to: points keep sign * p[axis] <= limit. The full shader
// and the CPU renderer clip with exactly these float constants.
struct ClipSide {
  int axis;
  float sign;  // +1: p[axis] <= limit; -1: -p[axis] <= limit
  float limit;
};
// The scene's box padded for the march's hit tolerance (a hit may be registered up to epsilon
// outside the surface): no sides when culling is off or the scene has no box.
std::vector<ClipSide> ray_clip_sides(const SceneGlsl& s, const RenderSettings& render);
std::vector<ClipSide> ray_clip_sides(const Bounds& scene, bool cull, const RenderSettings& render);

// The normal's difference vector over the field's gradient, to first order, for the march's normal
// method: where the field has divided parts, ambient occlusion reads value / (|difference| / this)
// (SceneGlsl::divided), in the full shader and its CPU twin alike.
double gradient_scale(const MarchSettings& m);

// The uniforms a full shader adds (camera and viewport), with defaults from the render block.
std::vector<UniformInfo> full_shader_uniforms(const RenderSettings& render = {});

// ---- The interface the per-kind GLSL implementations (glsl/shape_glsl.cpp, and through it the kinds' GLSL bodies) write through.
class GlslWriter {
 public:
  GlslWriter(const Module& m, Target t, const CullPlan* cull = nullptr, TableData table_data = TableData::Constants);
  const Module& module() const { return *module_; }
  // The culling of a union node, or null (no plan, or the node is not culled).
  const UnionCulling* culling(NodeId id) const { return cull_ ? cull_->find(id) : nullptr; }
  const Node& node(NodeId id) const { return module_->node(id); }
  // Writing the colour function (spec/nodes.md, "Colour"): each shape also leaves its colour, an
  // expression read with colour() after co_await shape(...), and the combining kinds write the
  // colour their rule gives (set_colour). Off: colours are not written, and color nodes are their
  // child.
  bool colour_mode() const { return colour_mode_; }
  const std::string& colour() const { return colour_; }  // of the shape reached last
  void set_colour(std::string expr) { colour_ = std::move(expr); }
  std::string colour_var(const std::string& expr, NodeId owner);  // declares a vec3 temporary
  Target target() const { return target_; }

  std::string value(NodeId v);                           // an expression for a value node
  // The distance variable of a shape at point p: `co_await w.shape(kid, p)` from a kind's code (a
  // coroutine, so that a graph 1,000 levels deep does not recurse on the native stack).
  Task<std::string> shape(NodeId id, std::string p);
  std::string point(const std::string& expr, NodeId owner);  // declares a vec3 temporary
  std::string dist(const std::string& expr, NodeId owner);   // declares a float temporary
  std::string fresh(const std::string& prefix);
  void statement(const std::string& text, NodeId owner);
  void open_block(const std::string& header, NodeId owner);  // "for (...) {", new memo scope
  void close_block(NodeId owner);
  void use_helper(const std::string& name);
  // The name of a const vec3 array (arrays of equal content share one; `prefix` names a new one).
  std::string array_global(NodeId const_array, const std::string& prefix = "sdfc_points");
  void global(const std::string& line, NodeId owner);      // a line among the globals (const arrays)
  // While set, value(v) is `expr`: how a union table's model child reads its row's constants
  // (glsl/union_tables.cpp). Only constants are overridden.
  void override_value(NodeId v, const std::string& expr) { overrides_[v] = expr; }
  void clear_overrides() { overrides_.clear(); }
  bool overridden(NodeId v) const { return overrides_.count(v) > 0; }
  // Union table data: with TableData::Texture, `vec4s` (4 floats each) are appended to the tables'
  // texture and the returned function maps a vec4 index expression to the GLSL that reads it; with
  // Constants, they become the const vec4 array `name` (declared for `owner`).
  TableData table_data() const { return table_data_; }
  std::function<std::string(const std::string&)> table_array(const std::string& name, const std::vector<float>& vec4s,
                                                             NodeId owner);
  // The group boxes of culled instances: a const array for a static one, else the param's groups
  // uniform (declared with the positions' default groups).
  std::string instance_groups(NodeId positions, const InstancesCulling& plan);
  const InstancesCulling* instances_culling(NodeId id) const { return cull_ ? cull_->find_instances(id) : nullptr; }

  SceneGlsl finish(NodeId root);
  // The same with the colour function too, written from `coloured` (the module before colour was
  // stripped, without culling); its arrays and uniforms are shared with sceneSDF's.
  SceneGlsl finish(NodeId root, const Module& coloured);

 private:
  GlslCode function_body(NodeId root, std::string& result);
  SceneGlsl declarations() const;  // uniforms, arrays and helpers the functions written so far use
  const Module* module_;
  Target target_;
  const CullPlan* cull_;
  std::map<std::string, int> counters_;
  // Per scope: (shape, point) -> (distance variable, colour expression).
  std::vector<std::map<std::pair<NodeId, std::string>, std::pair<std::string, std::string>>> memo_;
  bool colour_mode_ = false;
  std::string colour_;
  std::map<NodeId, std::string> value_names_;
  std::set<std::string> helpers_;
  std::set<int> uniform_params_;
  std::set<int> count_params_;
  std::map<std::vector<double>, std::string> arrays_;  // by content: sceneSDF and sceneColor share them
  std::map<int, std::pair<std::size_t, std::size_t>> group_params_;  // param -> (group size, count)
  std::map<NodeId, std::string> group_arrays_;
  std::map<NodeId, std::string> overrides_;
  TableData table_data_;
  std::vector<float> table_texels_;  // the tables' texture, 4 floats per texel
  GlslCode prelude_, body_, globals_;
  int indent_ = 1;
};

// Generated names (spec/scene-format.md, "Generated names"). A param's uniform is "u_" + its name,
// which engines set by that name; nothing else the compiler generates starts with "u_". Every other
// global is in the "sdfc_" namespace, which no param uniform can enter: helpers ("sdfc_box"), the
// active length of an array param ("sdfc_count_" + its name: a param name starts with a letter and
// has no "__", so this never contains "__" either) and the full shader's own uniforms below.
inline std::string param_uniform_name(const std::string& param) { return "u_" + param; }
inline std::string param_count_uniform_name(const std::string& param) { return "sdfc_count_" + param; }
// The group boxes of a culled instances node's positions (passes/culling.h, instance_group_boxes).
inline std::string param_groups_uniform_name(const std::string& param) { return "sdfc_groups_" + param; }
inline constexpr const char* kResolutionUniform = "sdfc_resolution";        // vec2, pixels
inline constexpr const char* kCameraPositionUniform = "sdfc_camera_position";  // vec3
inline constexpr const char* kCameraTargetUniform = "sdfc_camera_target";    // vec3
inline constexpr const char* kCameraFovUniform = "sdfc_camera_fov";          // float, vertical degrees

// The scene's source name (a file name: anything but "/" and NUL) as it may be written into a `//`
// comment of the generated code: printable ASCII except the backslash (which would splice the next
// line into the comment), anything else, newlines included, replaced by '?', and at most
// kMaxCommentNameLength characters (a longer name is cut and ends in "..."). Nothing from outside
// reaches the code except as a checked identifier or number.
inline constexpr std::size_t kMaxCommentNameLength = 120;
inline std::string comment_safe_name(const std::string& name) {
  std::string out;
  for (char ch : name) {
    if (out.size() == kMaxCommentNameLength) {
      out.replace(out.size() - 3, 3, "...");
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    out += c >= 0x20 && c <= 0x7e && c != '\\' ? ch : '?';
  }
  return out;
}

// Float literals as the generated code spells them: the value rounded to float, printed so it reads
// back exactly (a negative one in parentheses); a vec3 of equal components as vec3(x).
std::string glsl_literal(double v);
std::string glsl_vec3_literal(const double* v);
std::string glsl_vec3_literal(const std::array<float, 3>& v);

// The GLSL names of a param's uniform and of an array param's active-length uniform.
std::string uniform_name(const Param& p);
std::string uniform_count_name(const Param& p);

// A union table (passes/culling.h) folded into the union's value `acc` at point p: its constants
// and boxes as const arrays, its model child's code once, in a loop over the table's hierarchy.
Task<void> emit_union_table(GlslWriter& w, NodeId union_id, std::string p, const UnionCulling& plan, const UnionTable& table,
                            std::string acc);

// Per-kind GLSL: appends the code for shape node `id` at point `p`, returns its distance variable.
// A coroutine (support/task.h): it reaches its children with `co_await w.shape(kid, q)`.
Task<std::string> emit_shape_kind(GlslWriter& w, NodeId id, std::string p);
// Every helper the output may hold (HelperSource: catalogue/kind_body.h), in output order.
const std::vector<HelperSource>& helper_sources();

}  // namespace sdfc
