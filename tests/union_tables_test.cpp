// Union tables (passes/culling.h, glsl/union_tables.cpp): children of one shape kept as data and
// evaluated by one copy of their code in a loop. The plan covers every child once, the code stays
// the same size as the union grows, and the table shader gives the written-out shader's values.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "check/sample_points.h"
#include "passes/culling.h"
#include "support/gl_fixture.h"
#include "support/scene_samples.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;
using nlohmann::json;

namespace {

Module optimized(const Scene& s) { return optimize(lower_scene(s)); }

// The lines of sceneSDF in a compiled snippet (the globals, where the tables are, excluded).
std::size_t function_lines(const std::string& glsl) {
  std::size_t at = glsl.find("float sceneSDF(vec3 p) {");
  REQUIRE(at != std::string::npos);
  return static_cast<std::size_t>(std::count(glsl.begin() + static_cast<std::ptrdiff_t>(at), glsl.end(), '\n'));
}

// The written-out shader's distances (`--no-tables`) at the points.
std::vector<double> written_out_values(const Scene& s, const std::vector<glm::dvec3>& points) {
  CompileOptions o;
  o.tables = false;
  CompileOutput out = compile_scene(s, o, "tables.json");
  gl::DistanceEvaluator gpu(gl_context(), out.glsl, out.uniforms);
  std::vector<glm::vec3> f;
  for (const auto& p : points) f.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
  std::vector<float> d = gpu.evaluate(f);
  return {d.begin(), d.end()};
}

// Rows whose shapes test what a table must get right: constants shared within a row in some rows
// and not in others (two shapes), a mirror whose offset is zero in some rows, a param every row
// reads, rotations, a nested union and a smooth blend whose k differs by row, and scales.
json tricky_union() {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> pos(-12, 12), size(0.3, 1.2);
  auto at = [&](double y) { return json{pos(rng), y + 0.2 * pos(rng), pos(rng)}; };
  auto moved = [](json offset, json child) { return json{{"op", "translate"}, {"offset", offset}, {"child", child}}; };
  json kids = json::array();
  for (int i = 0; i < static_cast<int>(kMinTableRows); ++i) {
    // Offset equal to the half size (one constant node) in one shape, not in the other.
    double c = size(rng), e = 2 * size(rng);
    kids.push_back(moved({c + 3 * (i % 8), c, c}, {{"op", "box"}, {"half_size", {c, c, c}}}));
    kids.push_back(moved({e, e, e}, {{"op", "box"}, {"half_size", {e, e, e}}}));
    json mirror_offset = i % 2 ? json{0, 0, 0} : json{size(rng), 0, 0};
    kids.push_back({{"op", "mirror"}, {"axes", "x"}, {"offset", mirror_offset},
                    {"child", moved(at(4), {{"op", "sphere"}, {"radius", size(rng)}})}});
    kids.push_back(moved(at(-4), {{"op", "sphere"}, {"radius", {{"param", "r"}}}}));
    json round_box = {{"op", "round_box"}, {"half_size", {size(rng), 0.4, 0.3}}, {"radius", 0.1}};
    kids.push_back(moved(at(8), {{"op", "rotate"}, {"axis", {0, 1, 0.3}}, {"angle", 36 * i + 5}, {"child", round_box}}));
    json pair = json::array({moved(at(-8), {{"op", "sphere"}, {"radius", size(rng)}}),
                             moved(at(-8), {{"op", "torus"}, {"major_radius", 0.8}, {"minor_radius", 0.2}})});
    kids.push_back({{"op", "union"}, {"children", pair}});
    json blob = json::array({{{"op", "sphere"}, {"radius", 0.5}}, moved({0.6, 0, 0}, {{"op", "box"}, {"half_size", {0.3, 0.3, 0.3}}})});
    kids.push_back(moved(at(12), {{"op", "smooth_union"}, {"k", 0.1 + 0.02 * i}, {"children", blob}}));
    kids.push_back(moved(at(-12), {{"op", "scale"}, {"factor", 0.5 + 0.05 * i}, {"child", {{"op", "octahedron"}, {"size", 1}}}}));
  }
  return {{"version", 1},
          {"params", {{"r", {{"type", "float"}, {"default", 0.7}, {"min", 0.2}, {"max", 1.5}}}}},
          {"root", {{"op", "union"}, {"children", kids}}}};
}

}  // namespace

TEST_CASE("a union keeps 16 or more children of one shape in tables and every child once") {
  Module m = optimized(scene_from(scattered_union("union", 400, 7).dump()));
  CullPlan plan = plan_culling(m);
  REQUIRE(plan.culled_unions() == 1);
  const UnionCulling& u = plan.unions[0];
  // Five kinds of child, each a table; the first child seeds the value outside them.
  REQUIRE(u.tables.size() == 5);
  std::vector<std::uint32_t> order = u.order;
  std::sort(order.begin(), order.end());
  for (std::uint32_t i = 0; i < order.size(); ++i) CHECK(order[i] == i);
  CHECK(order.size() == 400);
  std::size_t rows = 0;
  for (const UnionTable& t : u.tables) {
    rows += t.end - t.begin;
    // Every row holds its offset (3 floats) and at least one differing field of its primitive.
    CHECK(t.stride >= 4);
    CHECK(t.data.size() == (t.end - t.begin) * t.stride);
  }
  CHECK(rows == 399);
  CHECK(plan_culling(m, false).tables() == 0);
  // Fewer than kMinTableRows children of a shape stay written out (75: 15 of each kind).
  static_assert(kMinTableRows == 16);
  CHECK(plan_culling(optimized(scene_from(scattered_union("union", 75, 7).dump()))).tables() == 0);
}

// The pipeline's culling stage is data both backends read (issue 27): the evaluator given the
// compile's plan, tables included, walks the tables' hierarchies as the shader's loops do. A hard
// union's value does not depend on the grouping, so it must equal the unculled evaluation and the
// evaluator's own plan bit for bit.
TEST_CASE("the evaluator walks the compile's own culling plan with its tables") {
  const Scene s = scene_from(scattered_union("union", 300, 11).dump());
  CompileOutput out = compile_scene(s, {}, "u.json");
  REQUIRE(out.culling.tables() >= 5);  // the plan holds tables: the walk below reaches them
  Evaluator<float> with_tables(out.module, out.culling);
  Evaluator<float> own(out.module);
  Evaluator<float> unculled(out.module, {}, false);
  std::size_t compared = 0;
  for (const auto& p : random_points(11, 4000, 12.0)) {
    const float a = with_tables.distance_at(p), b = own.distance_at(p), c = unculled.distance_at(p);
    CHECK(a == c);
    CHECK(b == c);
    ++compared;
  }
  CHECK(compared == 4000);
  CompileOutput other = compile_scene(scene_from(scattered_union("union", 40, 2).dump()), {}, "v.json");
  CHECK_THROWS_AS(Evaluator<float>(out.module, other.culling), InternalError);
}

TEST_CASE("the code of a union of tables does not grow with its children") {
  CompileOutput small = compile_scene(scene_from(scattered_union("union", 200, 3).dump()), {}, "u.json");
  CompileOutput big = compile_scene(scene_from(scattered_union("union", 2000, 3).dump()), {}, "u.json");
  CompileOptions written;
  written.tables = false;
  CompileOutput big_written = compile_scene(scene_from(scattered_union("union", 2000, 3).dump()), written, "u.json");
  // The same loops over longer arrays: the function's lines are the same in number.
  CHECK(function_lines(big.glsl) == function_lines(small.glsl));
  CHECK(function_lines(small.glsl) < 150);
  CHECK(function_lines(big_written.glsl) > 2000);
}

TEST_CASE("table and written-out shaders pass the differential check and the evaluator culls exactly") {
  for (const json& scene : {scattered_union("union", 300, 11), tricky_union()}) {
    Scene s = scene_from(scene.dump());
    Module m = optimized(s);
    CullPlan plan = plan_culling(m);
    INFO(scene.dump().substr(0, 200));
    REQUIRE(plan.tables() >= 5);
    PointSet pts = check_points(m, 10000, 5);
    gl::ShaderCheck r = gl::check_scene(gl_context(), s, pts.points);
    INFO(r.shader.summary());
    CHECK(r.shader_not_run.empty());
    CHECK(r.ok());  // within the policy, and enough of the points compared (kMinComparedShare)
    CHECK(r.shader.non_finite == 0);
    // The written-out shader too. The two run the same operations on the same float constants,
    // but a driver may compile a literal operand differently from one read from an array (llvmpipe
    // turns a division by a constant into a product with its reciprocal, and fuses products and
    // sums), so they are not bit-identical (here about 90% of the values are): each is held to the
    // double reference under the policy instead, where a row read wrongly would stand out by far.
    std::vector<double> without = written_out_values(s, pts.points);
    DifferentialReport written = compare_to_reference(m, pts.points, without, "written-out shader");
    INFO(written.summary());
    CHECK(written.ok());
    CHECK(written.non_finite == 0);
    // And the evaluator (one hierarchy, no tables): culled and unculled values are identical.
    Evaluator<double> culled(m, {}, true), plain(m, {}, false);
    std::size_t eval_differ = 0;
    for (const auto& p : pts.points) eval_differ += !(culled.distance({p.x, p.y, p.z}) == plain.distance({p.x, p.y, p.z}));
    CHECK(eval_differ == 0);
  }
}

TEST_CASE("tables compile for every target as snippets and full shaders with either table data") {
  Scene s = scene_from(tricky_union().dump());
  for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450, Target::Shadertoy}) {
    for (TableData data : {TableData::Texture, TableData::Constants}) {
      for (bool full : {false, true}) {
        CompileOptions o;
        o.target = t;
        o.full_shader = full;
        o.table_data = data;
        INFO(target_name(t) << (full ? " full shader" : " snippet") << (data == TableData::Texture ? " texture" : " const"));
        CompileOutput out = compile_scene(s, o, "tables.json");  // glslang validates, or this throws
        // Shadertoy takes no textures of ours: its tables are always const arrays.
        const bool texture = data == TableData::Texture && t != Target::Shadertoy;
        CHECK((out.glsl.find("sdfc_table0_boxes") != std::string::npos) == !texture);
        CHECK((out.glsl.find("texelFetch(sdfc_tables") != std::string::npos) == texture);
        std::size_t texture_uniforms = 0;
        for (const auto& u : out.uniforms) texture_uniforms += u.role == "tables";
        CHECK(texture_uniforms == (texture ? 1u : 0u));
        // GLSL ES would read a default (lowp) sampler at low precision.
        if (texture && t == Target::Glsl300es) CHECK(out.glsl.find("uniform highp sampler2D sdfc_tables;") != std::string::npos);
        if (texture && t == Target::Vulkan450)
          CHECK(out.glsl.find("layout(set = 0, binding = 1) uniform sampler2D sdfc_tables;") != std::string::npos);
      }
    }
  }
}

TEST_CASE("the tables' texture holds each table's rows and boxes in the documented layout") {
  Scene s = scene_from(scattered_union("union", 400, 7).dump());
  CompileOutput out = compile_scene(s, {}, "tables.json");
  const UniformInfo* tex = nullptr;
  for (const auto& u : out.uniforms)
    if (u.role == "tables") tex = &u;
  REQUIRE(tex != nullptr);
  CHECK(tex->name == "sdfc_tables");
  CHECK(tex->type == "sampler2D");
  // Whole rows of 1024 RGBA texels.
  REQUIRE(tex->default_value.size() % (4 * kTableTextureWidth) == 0);
  // Table 0's rows come first, each padded to whole texels (spec/nodes.md, "Union tables").
  CullPlan plan = plan_culling(out.module);
  REQUIRE(!plan.unions.empty());
  const UnionTable& t0 = plan.unions[0].tables.at(0);
  const std::size_t quads = (t0.stride + 3) / 4;
  for (std::size_t r = 0; r < t0.end - t0.begin; ++r)
    for (std::size_t c = 0; c < t0.stride; ++c)
      CHECK(static_cast<float>(tex->default_value[4 * quads * r + c]) == t0.data[r * t0.stride + c]);
  // The shader reads table 0's first box right after its rows.
  const std::size_t boxes_at = quads * (t0.end - t0.begin);
  CHECK(out.glsl.find("sdfc_table_texel(" + std::to_string(boxes_at) + " + 2 * t0)") != std::string::npos);
  // The --uniforms JSON carries the texels and the size.
  nlohmann::json doc = uniforms_json(out.uniforms, Target::Glsl410, 1.0);
  const nlohmann::json* entry = nullptr;
  for (const auto& u : doc["uniforms"])
    if (u["role"] == "tables") entry = &u;
  REQUIRE(entry != nullptr);
  CHECK((*entry)["format"] == "rgba32f");
  CHECK((*entry)["width"] == kTableTextureWidth);
  CHECK((*entry)["height"].get<std::size_t>() * kTableTextureWidth * 4 == (*entry)["texels"].size());
  CHECK((*entry)["texels"].size() == tex->default_value.size());
  nlohmann::json vulkan = uniforms_json(out.uniforms, Target::Vulkan450, 1.0);
  for (const auto& u : vulkan["uniforms"])
    if (u["role"] == "tables") CHECK(u["binding"] == kTableTextureBinding);
}

TEST_CASE("table data in the texture and in const arrays give identical distances and images") {
  json scene = scattered_union("union", 300, 11);
  scene["render"] = {{"camera", {{"position", {0, 14, 30}}, {"target", {0, 0, 0}}, {"fov", 50}}}, {"shading", "lit"}};
  Scene s = scene_from(scene.dump());
  Module m = optimized(s);
  REQUIRE(plan_culling(m).tables() >= 5);
  CompileOptions texture, constants;
  constants.table_data = TableData::Constants;
  // Distances: the same operations on the same floats, read from a texture or from an array.
  PointSet pts = check_points(m, 4000, 3);
  std::vector<glm::vec3> f;
  for (const auto& p : pts.points) f.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
  CompileOutput a = compile_scene(s, texture, "t.json"), b = compile_scene(s, constants, "t.json");
  gl::DistanceEvaluator ga(gl_context(), a.glsl, a.uniforms), gb(gl_context(), b.glsl, b.uniforms);
  std::vector<float> da = ga.evaluate(f), db = gb.evaluate(f);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < da.size(); ++i) differ += !(da[i] == db[i]);
  CHECK(differ == 0);
  // The tables' texture is the program's, not a uniform to set.
  CHECK_THROWS_AS(ga.set_uniform_values("sdfc_tables", {0.0f}), std::invalid_argument);
  // Images through the renderer, which binds the texture for every draw.
  texture.full_shader = constants.full_shader = true;
  CompileOutput fa = compile_scene(s, texture, "t.json"), fb = compile_scene(s, constants, "t.json");
  gl::ImageRenderer ra(gl_context(), fa.glsl, fa.uniforms), rb(gl_context(), fb.glsl, fb.uniforms);
  std::vector<unsigned char> ia = ra.render(64, 48), ib = rb.render(64, 48);
  CHECK(ia == ib);
  // And the picture shows the scene: rays hit it on a good part of the image.
  texture.mode = RenderMode::HitMask;
  CompileOutput mask = compile_scene(s, texture, "t.json");
  std::vector<unsigned char> hits = gl::ImageRenderer(gl_context(), mask.glsl, mask.uniforms).render(64, 48);
  std::size_t hit = 0;
  for (std::size_t i = 0; i < hits.size(); i += 4) hit += hits[i] == 255;
  CHECK(hit > hits.size() / 4 / 20);
  CHECK_THROWS_AS(ra.set_uniform_values("sdfc_tables", {0.0f}), std::invalid_argument);
}
