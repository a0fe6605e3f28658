// The emitter: only used helpers, determinism, uniforms per target, and glslang rejections mapped
// back to scene nodes.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <map>
#include <set>

#include "glsl/validate_glslang.h"
#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {
std::string compile_text(const std::string& json, Target t = Target::Glsl410, bool full = false) {
  CompileOptions o;
  o.target = t;
  o.full_shader = full;
  return compile_scene(scene_from(json), o, "test.json").glsl;
}
const char* kSphere = R"({"version": 1, "root": {"op": "sphere", "radius": 1}})";
}  // namespace

TEST_CASE("the snippet contains only the helpers the scene uses") {
  std::string s = compile_text(kSphere);
  CHECK(s.find("float sdfc_sphere(") != std::string::npos);
  CHECK(s.find("float sdfc_length(") != std::string::npos);  // the sphere's overflow-free length
  for (const auto& h : helper_sources())
    if (h.name != "sdfc_sphere" && h.name != "sdfc_length") CHECK(s.find(h.name + "(") == std::string::npos);
  CHECK(s.find("#version") == std::string::npos);
  CHECK(s.find("uniform") == std::string::npos);
}

TEST_CASE("helpers pull in the helpers they call") {
  std::string s = compile_text(R"({"version": 1, "params": {"e": {"type": "vec3", "default": [10, 20, 30]}},
      "root": {"op": "rotate", "euler": {"param": "e"}, "child": {"op": "box", "half_size": 1}}})");
  auto euler = s.find("mat3 sdfc_rotation_euler(");
  auto axis = s.find("mat3 sdfc_rotation_axis_angle(");
  REQUIRE(euler != std::string::npos);
  REQUIRE(axis != std::string::npos);
  CHECK(axis < euler);
}

TEST_CASE("every sample of every node kind compiles for every target") {
  for (const auto& kind : catalogue()) {
    for (int v = 0; v < variant_count(kind); ++v) {
      for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450, Target::Shadertoy}) {
        INFO(kind.op << " variant " << v << " " << target_name(t));
        CHECK_NOTHROW(compile_text(sample_scene(kind, v).dump(), t));
      }
    }
  }
}

TEST_CASE("output is deterministic") {
  for (const auto& path : example_paths()) {
    std::string text = read_text(path);
    CHECK(compile_text(text) == compile_text(text));
    CHECK(compile_text(text, Target::Vulkan450, true) == compile_text(text, Target::Vulkan450, true));
  }
}

TEST_CASE("float literals round-trip exactly") {
  std::string s = compile_text(R"({"version": 1, "root": {"op": "sphere", "radius": 0.1}})");
  CHECK(s.find("sdfc_sphere(p, 0.1)") != std::string::npos);
  s = compile_text(R"({"version": 1, "root": {"op": "sphere", "radius": 3.4028234e38}})");
  CHECK(s.find("3.4028235e+38") != std::string::npos);  // FLT_MAX, shortest round-trip spelling
  s = compile_text(R"({"version": 1, "root": {"op": "translate", "offset": [-0.30000001, 2, 1e-7], "child": {"op": "sphere", "radius": 1}}})");
  CHECK(s.find("vec3(-0.3, 2.0, 1e-07)") != std::string::npos);
}

TEST_CASE("uniforms are declared per target") {
  const char* scene = R"({"version": 1, "params": {"r": {"type": "float", "default": 1.5, "min": 0, "max": 3},
      "pts": {"type": "vec3_array", "default": [[0, 0, 0], [1, 0, 0]], "max_count": 8}},
      "root": {"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": {"param": "r"}}}})";
  std::string gl = compile_text(scene, Target::Glsl410);
  CHECK(gl.find("uniform float u_r = 1.5;") != std::string::npos);
  CHECK(gl.find("uniform vec3 u_pts[8];") != std::string::npos);
  CHECK(gl.find("uniform int sdfc_count_pts = 2;") != std::string::npos);
  // The runtime may set more active entries than the array holds: the count is clamped.
  CHECK(gl.find("int n0 = min(sdfc_count_pts, 8);") != std::string::npos);
  CHECK(gl.find("if (n0 > 0) {") != std::string::npos);  // no instances: the far distance
  CHECK(gl.find("i0 < n0;") != std::string::npos);
  std::string es = compile_text(scene, Target::Glsl300es);
  CHECK(es.find("uniform float u_r;") != std::string::npos);  // ES has no uniform initializers
  std::string vk = compile_text(scene, Target::Vulkan450);
  CHECK(vk.find("layout(std140, set = 0, binding = 0) uniform SdfcParams {") != std::string::npos);
  CHECK(vk.find("  float u_r;") != std::string::npos);
}

TEST_CASE("a static array becomes a const array and a fixed loop") {
  std::string s = compile_text(R"({"version": 1, "params": {"pts": {"type": "vec3_array", "static": true,
      "default": [[0, 0, 0], [1, 0, 0], [0, 2, 0]]}},
      "root": {"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": 0.5}}})");
  CHECK(s.find("const vec3 sdfc_points0[3] = vec3[3](vec3(0.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 2.0, 0.0));") != std::string::npos);
  CHECK(s.find("i0 < 3;") != std::string::npos);
  CHECK(s.find("uniform") == std::string::npos);
}

TEST_CASE("shared subtrees at the same point are computed once") {
  std::string s = compile_text(R"({"version": 1, "nodes": {"b": {"op": "box", "half_size": 1}},
      "root": {"op": "union", "children": [{"op": "round", "radius": 0.1, "child": "b"}, {"op": "onion", "thickness": 0.1, "child": "b"}]}})");
  std::size_t calls = 0;
  for (std::size_t at = s.find("sdfc_box(p"); at != std::string::npos; at = s.find("sdfc_box(p", at + 1)) ++calls;
  CHECK(calls == 1);
}

TEST_CASE("full shaders validate and carry camera uniforms") {
  for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450}) {
    std::string s = compile_text(kSphere, t, true);
    CHECK(s.rfind("#version", 0) == 0);
    CHECK(s.find("sdfc_camera_position") != std::string::npos);
    CHECK(s.find("void main()") != std::string::npos);
    CHECK(glslang_check(s, t).ok);
  }
}

TEST_CASE("shadertoy: no version or precision or uniforms and params are constants and a mainImage to paste") {
  const char* scene = R"({"version": 1, "params": {"r": {"type": "float", "default": 1.5, "min": 0, "max": 3},
      "pts": {"type": "vec3_array", "default": [[0, 0, 0], [1, 0, 0]], "max_count": 4}},
      "root": {"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": {"param": "r"}}}})";
  for (bool full : {false, true}) {
    INFO((full ? "full shader" : "snippet"));
    std::string s = compile_text(scene, Target::Shadertoy, full);
    CHECK(s.find("#version") == std::string::npos);
    CHECK(s.find("precision ") == std::string::npos);
    CHECK(s.find("uniform ") == std::string::npos);
    CHECK(s.find("const float u_r = 1.5;") != std::string::npos);
    // The array is padded to max_count; the active count is a constant too.
    CHECK(s.find("const vec3 u_pts[4] = vec3[4](vec3(0.0), vec3(1.0, 0.0, 0.0), vec3(0.0), vec3(0.0));") != std::string::npos);
    CHECK(s.find("const int sdfc_count_pts = 2;") != std::string::npos);
    CHECK((s.find("void mainImage(out vec4 sdfc_frag_color, in vec2 frag)") != std::string::npos) == full);
    CHECK(s.find("void main()") == std::string::npos);
    // It is valid as Shadertoy compiles it (inside its prelude and main): the full shader as it is,
    // the snippet below a mainImage of the user's own, as the README says to paste it ...
    const std::string pasted = full ? s : s + "\nvoid mainImage(out vec4 c, in vec2 f) { c = vec4(sceneSDF(vec3(f, 0.0))); }\n";
    CHECK(glslang_check(pasted, Target::Shadertoy).ok);
    // ... the snippet alone defines no mainImage for Shadertoy's main to call ...
    if (!full) CHECK_FALSE(glslang_check(s, Target::Shadertoy).ok);
    // ... and it is not a stand-alone shader: the check would catch a missing wrapper.
    CHECK_FALSE(glslang_check(pasted, Target::Glsl300es).ok);
  }
  std::string full = compile_text(scene, Target::Shadertoy, true);
  CHECK(full.find("#define sdfc_resolution iResolution.xy") != std::string::npos);
  CHECK(full.find("const vec3 sdfc_camera_position = ") != std::string::npos);
  // The raymarcher itself is the ES shader's, line for line, from sceneSDF to the end.
  std::string es = compile_text(scene, Target::Glsl300es, true);
  auto from_scene = [](const std::string& t) { return t.substr(t.find("float sceneSDF(vec3 p)")); };
  std::string es_body = from_scene(es), st_body = from_scene(full);
  es_body.replace(es_body.find("void main() {\n  vec2 frag = gl_FragCoord.xy;\n"), 45, "void mainImage(out vec4 sdfc_frag_color, in vec2 frag) {\n");
  // ... but for the orbit by iMouse: its block after mainImage's opening line, and the eye it
  // places read where the ES shader reads the camera uniform.
  std::size_t orbit = st_body.find("  vec3 sdfc_eye = sdfc_camera_position;\n");
  REQUIRE(orbit != std::string::npos);
  std::size_t orbit_end = st_body.find("\n  }\n", orbit) + 5;
  CHECK(st_body.substr(orbit, orbit_end - orbit).find("iMouse") != std::string::npos);
  st_body.erase(orbit, orbit_end - orbit);
  for (std::size_t at = st_body.find("sdfc_eye"); at != std::string::npos; at = st_body.find("sdfc_eye", at))
    st_body.replace(at, 8, "sdfc_camera_position");
  CHECK(st_body == es_body);
}

TEST_CASE("a Shadertoy rejection keeps the pasted code's line numbers") {
  auto r = glslang_check("float f() { return 1.0; }\nvoid mainImage(out vec4 c, in vec2 p) { c = vec4(nope); }\n", Target::Shadertoy);
  REQUIRE_FALSE(r.ok);
  REQUIRE_FALSE(r.errors.empty());
  CHECK(r.errors[0].line == 2);
}

TEST_CASE("SPIR-V comes out for vulkan450 with the SPIR-V magic number") {
  CompileOptions o;
  o.target = Target::Vulkan450;
  o.spirv = true;
  auto out = compile_scene(scene_from(kSphere), o, "test.json");
  REQUIRE(out.spirv.size() > 5);
  CHECK(out.spirv[0] == 0x07230203u);
}

TEST_CASE("a glslang rejection is an internal error naming the GLSL line and the scene node") {
  Scene s = scene_from(R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
      {"op": "translate", "offset": [1, 0, 0], "child": {"op": "box", "half_size": 1}}]}})");
  Module m = optimize(lower_scene(s));
  m.file = "test.json";
  SceneGlsl parts = emit_scene(m, Target::Glsl410);
  GlslCode code = assemble_full_shader(parts, Target::Glsl410, "test.json");
  // Break the line generated for the box, as a buggy emitter would.
  bool broken = false;
  for (std::size_t i = 0; i < code.lines.size(); ++i) {
    if (code.lines[i].find("sdfc_box(p") != std::string::npos && code.lines[i].find("float d") != std::string::npos) {
      code.lines[i] = "  float d1 = sdfc_box(p0, undeclared_name);";
      broken = true;
    }
  }
  REQUIRE(broken);
  CHECK_THROWS_WITH(validate_generated(code, Target::Glsl410, m, nullptr),
                    Catch::Contains("internal error: glslang rejected the generated glsl410 code at line") &&
                        Catch::Contains("generated for scene node test.json:/root/children/1/child") &&
                        Catch::Contains("undeclared_name"));
}

TEST_CASE("glslang validation reports errors with line numbers") {
  auto r = glslang_check("#version 410 core\nout vec4 c;\nvoid main() { c = vec4(nope); }\n", Target::Glsl410);
  REQUIRE_FALSE(r.ok);
  REQUIRE_FALSE(r.errors.empty());
  CHECK(r.errors[0].line == 3);
  // The snippet alone parses but has no entry point: linking catches it.
  auto nomain = glslang_check("#version 410 core\nfloat f() { return 1.0; }\n", Target::Glsl410);
  CHECK_FALSE(nomain.ok);
}

TEST_CASE("param names that look like generated names compile for every target and shader kind") {
  // Each of these names is a valid identifier; with the old scheme several collided with a generated
  // name (u_p_count from "p" and "p_count", the camera uniforms, "u_p__count" from "p_").
  const std::vector<std::string> floats = {"p_count", "resolution", "camera_fov", "sdfc_x", "sdfc_count_p", "d0",
                                           "p0", "v0", "n0", "i0", "main", "mainImage", "sceneSDF", "length",
                                           "float", "uniform", "frag", "uv", "rd", "t", "steps", "n", "focal",
                                           "SDFC_EPSILON", "SDFC_MAX_STEPS", "iResolution", "iTime", "gl_x", "u_p",
                                           "sdfc_frag_color", "sdfc_resolution", "sdfc_harness_color", "c", "f",
                                           "sceneColor", "c0", "t0", "albedo", "sdfc_colours0"};
  const std::vector<std::string> vec3s = {"camera_position", "camera_target", "pos", "forward", "vec3"};
  const std::vector<std::string> arrays = {"p", "p_", "sdfc", "count"};
  nlohmann::json scene = {{"version", 1}, {"params", nlohmann::json::object()}};
  nlohmann::json children = nlohmann::json::array();
  for (std::size_t i = 0; i < floats.size(); ++i) {
    scene["params"][floats[i]] = {{"type", "float"}, {"default", 0.5}, {"min", 0}, {"max", 1}};
    const std::string& v = vec3s[i % vec3s.size()];
    // Coloured too, so that the colour function's names (sceneColor, its c0 and t0 locals, the
    // colour arrays) meet the same names.
    children.push_back({{"op", "translate"},
                        {"offset", {{"param", v}}},
                        {"color", {{"param", "color"}}},
                        {"child", {{"op", "sphere"}, {"radius", {{"param", floats[i]}}}}}});
  }
  scene["params"]["color"] = {{"type", "vec3"}, {"default", {0.2, 0.4, 0.6}}, {"min", 0}, {"max", 1}};
  scene["params"]["colours"] = {{"type", "vec3_array"}, {"default", {{1, 0, 0}}}, {"min", 0}, {"max", 1}, {"max_count", 2}};
  for (const auto& v : vec3s) scene["params"][v] = {{"type", "vec3"}, {"default", {1, 2, 3}}};
  for (const auto& a : arrays) {
    scene["params"][a] = {{"type", "vec3_array"}, {"default", {{0, 0, 0}, {1, 0, 0}}}, {"max_count", 3}};
    children.push_back({{"op", "instances"}, {"positions", a}, {"colors", "colours"}, {"child", {{"op", "sphere"}, {"radius", 0.25}}}});
  }
  scene["root"] = {{"op", "union"}, {"children", children}};
  const Scene parsed = scene_from(scene.dump());
  for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450, Target::Shadertoy}) {
    for (bool full : {false, true}) {
      INFO(target_name(t) << (full ? " full shader" : " snippet"));
      CompileOptions o;
      o.target = t;
      o.full_shader = full;
      CompileOutput out;
      REQUIRE_NOTHROW(out = compile_scene(parsed, o, "names.json"));
      // Every param keeps its u_NAME uniform; every generated name is in the sdfc_ namespace.
      std::set<std::string> names;
      for (const auto& u : out.uniforms) {
        CHECK(names.insert(u.name).second);
        CHECK(u.name.find("__") == std::string::npos);
        if (u.role == "param") CHECK(u.name == "u_" + u.param);
        else CHECK(u.name.rfind("sdfc_", 0) == 0);
      }
      for (const auto& n : floats) CHECK(names.count("u_" + n));
      for (const auto& n : vec3s) CHECK(names.count("u_" + n));
      for (const auto& n : arrays) {
        CHECK(names.count("u_" + n));
        CHECK(names.count("sdfc_count_" + n));
      }
      CHECK(out.glsl.find("int sdfc_count_p_") != std::string::npos);
      CHECK(out.glsl.find("__") == std::string::npos);
    }
  }
}

TEST_CASE("no helper or full shader name is in the param uniform or array count namespace") {
  for (const auto& h : helper_sources()) {
    INFO(h.name);
    CHECK(h.name.rfind("sdfc_", 0) == 0);
    CHECK(h.name.rfind("sdfc_count_", 0) != 0);
  }
  for (const auto& u : full_shader_uniforms(RenderSettings{})) {
    INFO(u.name);
    CHECK(u.name.rfind("sdfc_", 0) == 0);
    CHECK(u.name.rfind("sdfc_count_", 0) != 0);
  }
  Param p;
  p.name = "p_";
  CHECK(uniform_name(p) == "u_p_");
  CHECK(uniform_count_name(p) == "sdfc_count_p_");
}

TEST_CASE("the source name in the header comment is printable ASCII on one line and capped") {
  CHECK(comment_safe_name("scene.json") == "scene.json");
  CHECK(comment_safe_name("a\nb\r\tc\\d\x7f\xc3\xa9") == "a?b??c?d???");
  CHECK(comment_safe_name(std::string(kMaxCommentNameLength, 'x')) == std::string(kMaxCommentNameLength, 'x'));
  std::string cut = comment_safe_name(std::string(1000, 'y'));
  CHECK(cut.size() == kMaxCommentNameLength);
  CHECK(cut.substr(cut.size() - 3) == "...");
  for (bool full : {false, true}) {
    CompileOptions o;
    o.full_shader = full;
    std::string s = compile_scene(scene_from(kSphere), o, "x\n#define length(v) 0.0\n// \\").glsl;
    CHECK(s.find("\n#define") == std::string::npos);
    CHECK(s.find("from x?#define length(v) 0.0?// ? for glsl410. Do not edit.\n") != std::string::npos);
  }
}

namespace {

// What the SPIR-V says of the one uniform block: its name, each member's Offset (by member name),
// each array member's ArrayStride, and its variable's DescriptorSet and Binding. A small reader of
// the instructions that carry these (SPIR-V 1.0 opcodes and decorations), enough to hold the
// uniforms JSON to what glslang laid out.
struct SpirvBlock {
  std::string name;
  std::map<std::string, long long> offsets, strides;
  long long set = -1, binding = -1;
};

SpirvBlock spirv_uniform_block(const std::vector<std::uint32_t>& w) {
  enum : std::uint32_t { kName = 5, kMemberName = 6, kTypeArray = 28, kTypeStruct = 30, kTypePointer = 32, kVariable = 59,
                         kDecorate = 71, kMemberDecorate = 72 };
  enum : std::uint32_t { kBlock = 2, kArrayStride = 6, kBinding = 33, kDescriptorSet = 34, kOffset = 35, kUniform = 2 };
  auto text = [&](std::size_t at, std::size_t end) {
    std::string s;
    for (std::size_t i = at; i < end; ++i)
      for (int b = 0; b < 4; ++b) {
        char c = static_cast<char>((w[i] >> (8 * b)) & 0xFF);
        if (c == 0) return s;
        s += c;
      }
    return s;
  };
  std::map<std::uint32_t, std::string> names;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::string> member_names;
  std::map<std::pair<std::uint32_t, std::uint32_t>, long long> member_offsets;
  std::map<std::uint32_t, long long> array_strides, sets, bindings;
  std::map<std::uint32_t, std::vector<std::uint32_t>> struct_members;
  std::map<std::uint32_t, std::uint32_t> pointer_to;  // uniform-class pointer type -> pointee
  std::map<std::uint32_t, std::uint32_t> variable_type;
  std::set<std::uint32_t> blocks;
  for (std::size_t i = 5; i < w.size();) {
    std::uint32_t op = w[i] & 0xFFFF, count = w[i] >> 16;
    REQUIRE(count >= 1);
    REQUIRE(i + count <= w.size());
    const std::size_t end = i + count;
    switch (op) {
      case kName: names[w[i + 1]] = text(i + 2, end); break;
      case kMemberName: member_names[{w[i + 1], w[i + 2]}] = text(i + 3, end); break;
      case kTypeStruct: struct_members[w[i + 1]].assign(w.begin() + static_cast<long>(i) + 2, w.begin() + static_cast<long>(end)); break;
      case kTypePointer:
        if (w[i + 2] == kUniform) pointer_to[w[i + 1]] = w[i + 3];
        break;
      case kVariable: variable_type[w[i + 2]] = w[i + 1]; break;
      case kDecorate:
        if (w[i + 2] == kBlock) blocks.insert(w[i + 1]);
        if (w[i + 2] == kArrayStride) array_strides[w[i + 1]] = w[i + 3];
        if (w[i + 2] == kDescriptorSet) sets[w[i + 1]] = w[i + 3];
        if (w[i + 2] == kBinding) bindings[w[i + 1]] = w[i + 3];
        break;
      case kMemberDecorate:
        if (w[i + 3] == kOffset) member_offsets[{w[i + 1], w[i + 2]}] = w[i + 4];
        break;
      default: break;
    }
    i = end;
  }
  REQUIRE(blocks.size() == 1);
  std::uint32_t s = *blocks.begin();
  SpirvBlock out;
  out.name = names[s];
  const auto& members = struct_members[s];
  for (std::uint32_t m = 0; m < members.size(); ++m) {
    std::string name = member_names[{s, m}];
    REQUIRE(member_offsets.count({s, m}));
    out.offsets[name] = member_offsets[{s, m}];
    if (array_strides.count(members[m])) out.strides[name] = array_strides[members[m]];
  }
  for (const auto& [var, type] : variable_type)
    if (pointer_to.count(type) && pointer_to[type] == s) {
      out.set = sets.count(var) ? sets[var] : -1;
      out.binding = bindings.count(var) ? bindings[var] : -1;
    }
  return out;
}

}  // namespace

// Issue 14: an engine binds the vulkan450 block from the uniforms JSON alone. Every kind of member
// the compiler declares (float, int, vec2, vec3, arrays of vec3) in one full shader, with a chosen
// set, binding and block name; the JSON's offsets and strides must be glslang's, exactly.
TEST_CASE("the uniforms JSON gives the std140 layout that the SPIR-V decorates") {
  Scene s = scene_from(R"({"version": 1,
    "params": {"r": {"type": "float", "default": 0.5, "min": 0.1, "max": 2},
               "o": {"type": "vec3", "default": [0, 1, 0], "min": [-2, -2, -2], "max": [2, 2, 2]},
               "balls": {"type": "vec3_array", "default": [[0, 0, 0], [1, 0, 0], [2, 0, 0]], "max_count": 40}},
    "root": {"op": "union", "children": [
      {"op": "translate", "offset": {"param": "o"}, "child": {"op": "sphere", "radius": {"param": "r"}}},
      {"op": "instances", "positions": "balls", "child": {"op": "sphere", "radius": 0.3}}]}})");
  CompileOptions o;
  o.target = Target::Vulkan450;
  o.full_shader = true;
  o.spirv = true;
  o.vulkan = {2, 5, "SceneParams"};
  CompileOutput out = compile_scene(s, o, "layout.json");
  SpirvBlock spv = spirv_uniform_block(out.spirv);
  nlohmann::json doc = uniforms_json(out.uniforms, Target::Vulkan450, 1.0, Bounds::unbounded(), o.vulkan);
  CHECK(spv.name == "SceneParams");
  CHECK(spv.set == 2);
  CHECK(spv.binding == 5);
  CHECK(doc["block"]["name"] == "SceneParams");
  CHECK(doc["block"]["set"] == 2);
  CHECK(doc["block"]["binding"] == 5);
  std::size_t members = 0;
  long long end = 0;
  std::set<std::string> types;
  for (const auto& u : doc["uniforms"]) {
    if (u["type"] == "sampler2D") continue;
    INFO(u.dump());
    ++members;
    types.insert(u["type"].get<std::string>() + (u.contains("array_size") ? "[]" : ""));
    const std::string name = u["name"];
    REQUIRE(spv.offsets.count(name));
    CHECK(u["offset"] == spv.offsets[name]);
    if (u.contains("array_size")) {
      REQUIRE(spv.strides.count(name));
      CHECK(u["array_stride"] == spv.strides[name]);
    } else {
      CHECK_FALSE(u.contains("array_stride"));
    }
    end = std::max(end, u["offset"].get<long long>() + u["size"].get<long long>());
  }
  CHECK(members == spv.offsets.size());  // the JSON lists every member of the block, no more
  CHECK(types == std::set<std::string>{"float", "int", "vec2", "vec3", "vec3[]"});
  // The block's size: the end of its last member, rounded up to 16 bytes (std140's block alignment).
  CHECK(doc["block"]["size"].get<long long>() >= end);
  CHECK(doc["block"]["size"].get<long long>() % 16 == 0);
  CHECK(doc["block"]["size"].get<long long>() < end + 16);
  // The defaults (set 0, binding 0, SdfcParams) are what the JSON says when nothing is chosen.
  CompileOptions d;
  d.target = Target::Vulkan450;
  d.full_shader = true;
  d.spirv = true;
  SpirvBlock plain = spirv_uniform_block(compile_scene(s, d, "layout.json").spirv);
  CHECK(plain.name == "SdfcParams");
  CHECK(plain.set == 0);
  CHECK(plain.binding == 0);
}
