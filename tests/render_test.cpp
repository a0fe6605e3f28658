// Headless rendering: the GL image of every example against its CPU twin (hit mask and colours),
// the heat map, and the effects rule: a scene's shader holds code only for the effects it enables.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "render/cpu_renderer.h"
#include "support/gl_fixture.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

struct Images {
  std::vector<unsigned char> gl, cpu;
};

Images render_both(const Scene& scene, RenderMode mode, int w, int h) {
  CompileOptions o;
  o.full_shader = true;
  o.mode = mode;
  CompileOutput out = compile_scene(scene, o, "test.json");
  gl::ImageRenderer gpu(gl_context(), out.glsl, out.uniforms);
  return {gpu.render(w, h), render::render_cpu(out.module, scene.render_settings, mode, w, h)};
}

std::string full_shader(const std::string& json) {
  CompileOptions o;
  o.full_shader = true;
  return compile_scene(scene_from(json), o, "test.json").glsl;
}

// The GL image of a scene against its CPU twin, hit mask and colours, under the image tolerance.
void check_gl_matches_cpu(const Scene& s, int w, int h) {
  // Hit mask: silhouettes may differ where a grazing ray's last steps straddle epsilon (float
  // built-ins differ by ulps between llvmpipe and the CPU): at most 1% of pixels.
  Images mask = render_both(s, RenderMode::HitMask, w, h);
  std::size_t mask_diff = 0, hits = 0;
  for (std::size_t i = 0; i < mask.gl.size(); i += 4) {
    mask_diff += mask.gl[i] != mask.cpu[i];
    hits += mask.cpu[i] == 255;
  }
  CHECK(hits > 100);  // the camera sees the scene
  CHECK(mask_diff <= static_cast<std::size_t>(w * h / 100));
  // Colours: 8-bit rounding and ulp differences in normals, shadows and fog give 1-2 levels; a
  // channel off by more than 8 levels (3%) is allowed on at most 2% of pixels (the silhouettes
  // and shadow edges above), and the mean difference stays under one level.
  Images color = render_both(s, RenderMode::Shaded, w, h);
  std::size_t far_off = 0;
  double total = 0;
  for (std::size_t i = 0; i < color.gl.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      int d = std::abs(int(color.gl[i + c]) - int(color.cpu[i + c]));
      worst = std::max(worst, d);
      total += d;
    }
    far_off += worst > 8;
  }
  CHECK(far_off <= static_cast<std::size_t>(w * h / 50));
  CHECK(total / (w * h * 3) < 1.0);
}

}  // namespace

TEST_CASE("every example renders the same on the GL path and the CPU path") {
  for (const auto& path : example_paths()) {
    INFO(path);
    check_gl_matches_cpu(scene_from(read_text(path)), 160, 120);
  }
}

TEST_CASE("every example renders the same on both paths with the relaxed march and a coarse shadow step") {
  for (const auto& path : example_paths()) {
    INFO(path);
    Scene s = scene_from(read_text(path));
    s.render_settings.march.method = MarchMethod::Relaxed;
    s.render_settings.march.relaxation = 1.8;
    s.render_settings.march.shadow_max_step = 8.0;
    check_gl_matches_cpu(s, 160, 120);
  }
}

TEST_CASE("the relaxed march falls back where an over-relaxed step would pass a thin plate") {
  // A plate 0.02 thick facing the camera 10 away: the first step lands 0.01 before it. Relaxed by
  // 1.9 the step would land 9 behind it, where the two spheres (9.99 and 8.97) leave a gap: the
  // march goes back to the safe step and hits. Step scale 1.9 without the fallback passes through.
  // No culling: clipping the rays to the plate's box would start them at the plate.
  const std::string base = R"({"version": 1, "root": {"op": "box", "half_size": [5, 5, 0.01]},
      "render": {"cull": false, "camera": {"position": [0, 0, 10], "target": [0, 0, 0], "fov": 20}, "march": )";
  auto centre_hits = [&](const std::string& march) {
    Images im = render_both(scene_from(base + march + "}}"), RenderMode::HitMask, 32, 24);
    std::size_t gl = 0, cpu = 0;
    for (std::size_t i = 0; i < im.gl.size(); i += 4) gl += im.gl[i] == 255, cpu += im.cpu[i] == 255;
    CHECK(gl == cpu);
    return gl;
  };
  const std::size_t all = 32 * 24;
  CHECK(centre_hits(R"({"method": "sphere"})") == all);  // the plate fills the view
  CHECK(centre_hits(R"({"method": "relaxed", "relaxation": 1.9})") == all);
  CHECK(centre_hits(R"({"step_scale": 1.9})") == 0);
}

TEST_CASE("the relaxed method and the shadow step cap reach the shader") {
  std::string relaxed = full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"march":
      {"method": "relaxed", "relaxation": 1.5}}})");
  CHECK(relaxed.find("const float SDFC_RELAXATION = 1.5;") != std::string::npos);
  CHECK(relaxed.find("if (sdfc_relax_back(r, t, omega, r_prev, taken)) continue;") != std::string::npos);
  CHECK(full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}})").find("SDFC_RELAXATION") == std::string::npos);
  std::string capped = full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"shading": "lit",
      "shadows": "soft", "march": {"shadow_max_step": 3}}})");
  CHECK(capped.find("t += clamp(h, 0.01, 3.0);") != std::string::npos);
  std::string hard = full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"shading": "lit",
      "shadows": "hard", "march": {"shadow_steps": 40, "method": "relaxed"}}})");
  CHECK(hard.find("for (int i = 0; i < 40; ++i) {") != std::string::npos);
  CHECK(hard.find("// Hard shadows, relaxed as sdfc_march is") != std::string::npos);
  // A careful step scale reaches the shadow rays too.
  std::string scaled = full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"shading": "lit",
      "shadows": "hard", "march": {"step_scale": 0.5}}})");
  CHECK(scaled.find("t += h * 0.5;") != std::string::npos);
  auto e = errors_of(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"march":
      {"method": "relaxd", "relaxation": 1, "shadow_max_step": 0, "shadow_steps": 0}}})");
  CHECK(has_error(e, "/render/march/method", "did you mean \"relaxed\"?"));
  CHECK(has_error(e, "/render/march/relaxation", ""));
  CHECK(has_error(e, "/render/march/shadow_max_step", ""));
  CHECK(has_error(e, "/render/march/shadow_steps", "a whole number from 1 to 100000"));
}

TEST_CASE("hard shadows are blocked below their own epsilon and no shadow ray leaves a surface facing away") {
  // The setting reaches the shader, and both paths draw it alike on an example with hard shadows.
  CHECK(full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"shading": "lit",
      "shadows": "hard", "march": {"shadow_epsilon": 0.003}}})").find("if (h < 0.003) return 0.0;") != std::string::npos);
  Scene primitives = scene_from(read_text(source_dir() + "/examples/primitives.json"));
  REQUIRE(primitives.render_settings.shadows == Shadows::Hard);
  primitives.render_settings.march.shadow_epsilon = 0.003;
  check_gl_matches_cpu(primitives, 160, 120);

  // Lit from straight below, every surface the camera above sees faces away from the light (or
  // is edge-on to it): no shadow ray at all.
  const std::string below = R"({"version": 1, "root": {"op": "union", "children": [
      {"op": "translate", "offset": [0, 1.3, 0], "child": {"op": "sphere", "radius": 1}},
      {"op": "box", "half_size": [4, 0.1, 4]}]},
      "render": {"shading": "lit", "shadows": "hard", "lights": [{"direction": [0, -1, 0]}],
                 "camera": {"position": [0, 9, 0.01], "target": [0, 0, 0], "fov": 60}}})";
  Scene s = scene_from(below);
  CompileOutput c = compile_scene(s, CompileOptions{}, "test.json");
  render::CpuRenderStats stats;
  render::render_cpu(c.module, s.render_settings, RenderMode::Shaded, 32, 32, &stats);
  CHECK(stats.evaluations > 0);
  CHECK(stats.shadow_evaluations == 0);
  // And the shader only traces a shadow ray where the surface faces the light.
  CHECK(full_shader(below).find("if (facing > 0.0) light += ") != std::string::npos);

  // Settings that do nothing where they are say so (and the scene is still accepted).
  DiagnosticSink sink("test.json");
  Scene warned;
  REQUIRE(load_scene_text(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"shading": "lit",
      "shadows": "soft", "march": {"shadow_epsilon": 0.01, "relaxation": 1.5}}})", sink, warned));
  CHECK(has_error(sink.all(), "/render/march/shadow_epsilon", "only with \"shadows\": \"hard\""));
  CHECK(has_error(sink.all(), "/render/march/relaxation", "no effect with \"method\": \"sphere\""));
  auto e = errors_of(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"march": {"shadow_epsilon": 0}}})");
  CHECK(has_error(e, "/render/march/shadow_epsilon", ""));
}

TEST_CASE("render --time draws a body-driven param on the GL path and on the CPU path") {
  // A sphere placed by a vec3 param that a physics body drives: after 3 s it rests on the floor.
  const std::string path = (std::filesystem::temp_directory_path() / "sdfc-bound-body-gl.json").string();
  std::ofstream(path) << R"({"version": 1,
    "params": {"ball": {"type": "vec3", "default": [0, 3, 0]}},
    "physics": {"box": {"min": [-2, 0, -2], "max": [2, 4, 2]}, "bodies": [{"drives": "ball", "radius": 0.5, "restitution": 0}]},
    "root": {"op": "translate", "offset": {"param": "ball"}, "child": {"op": "sphere", "radius": 0.5}}})";
  for (const char* how : {"", " --cpu"}) {
    const std::string png = path + (*how ? ".cpu.png" : ".gl.png");
    std::filesystem::remove(png);
    RunResult r = run_sdfc("render " + path + " -o " + png + " --width 32 --height 24 --time 3 --stats" + how);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("physics: 1 bodies, 360 steps to t=3") != std::string::npos);
    CHECK(std::filesystem::exists(png));
  }
}

TEST_CASE("the heat map shows march steps and agrees between GL and CPU") {
  Scene s = scene_from(read_text(source_dir() + "/examples/fractal.json"));
  Images heat = render_both(s, RenderMode::Heatmap, 96, 72);
  std::set<int> reds;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < heat.gl.size(); i += 4) {
    reds.insert(heat.gl[i]);
    CHECK(heat.gl[i + 2] == 0);  // black through red to yellow: no blue
    differ += std::abs(int(heat.gl[i]) - int(heat.cpu[i])) > 4;
  }
  CHECK(reds.size() > 10);  // many different step counts
  CHECK(differ <= heat.gl.size() / 4 / 50);
}

TEST_CASE("a scene's shader contains code only for the effects it enables") {
  const std::string base = R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": )";
  std::string plain = full_shader(base + R"({"shading": "normals"}})");
  for (const char* absent : {"sdfc_shadow", "sdfc_ambient_occlusion", "albedo", "exp(-"}) CHECK(plain.find(absent) == std::string::npos);
  std::string lit = full_shader(base + R"({"shading": "lit"}})");
  CHECK(lit.find("albedo") != std::string::npos);
  for (const char* absent : {"sdfc_shadow", "sdfc_ambient_occlusion", "exp(-"}) CHECK(lit.find(absent) == std::string::npos);
  std::string all = full_shader(base + R"({"shading": "lit", "shadows": "soft", "ambient_occlusion": true, "fog": {"density": 0.1}}})");
  for (const char* present : {"float sdfc_shadow(", "float sdfc_ambient_occlusion(", "exp(-0.1 * t)", "min(res, 8.0 * h / t)"})
    CHECK(all.find(present) != std::string::npos);
  std::string hard = full_shader(base + R"({"shading": "lit", "shadows": "hard"}})");
  CHECK(hard.find("if (h < SDFC_EPSILON) return 0.0;") != std::string::npos);
  CHECK(hard.find("min(res,") == std::string::npos);
  CompileOptions heat;
  heat.full_shader = true;
  heat.mode = RenderMode::Heatmap;
  std::string heatmap = compile_scene(scene_from(base + R"({"shading": "lit", "shadows": "soft"}})"), heat, "t.json").glsl;
  CHECK(heatmap.find("sdfc_normal") == std::string::npos);  // the heat map needs no shading at all
  CHECK(heatmap.find("sdfc_shadow") == std::string::npos);
}

TEST_CASE("march settings reach the shader") {
  std::string s = full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"march":
      {"max_steps": 77, "epsilon": 0.01, "epsilon_mode": "absolute", "max_distance": 33, "normals": "central", "normal_step": 0.002}}})");
  CHECK(s.find("const int SDFC_MAX_STEPS = 77;") != std::string::npos);
  CHECK(s.find("const float SDFC_EPSILON = 0.01;") != std::string::npos);
  CHECK(s.find("if (d < SDFC_EPSILON) return t;") != std::string::npos);
  CHECK(s.find("const float SDFC_MAX_DISTANCE = 33.0;") != std::string::npos);
  CHECK(s.find("sceneSDF(p + vec3(0.002, 0.0, 0.0)) - sceneSDF(p - vec3(0.002, 0.0, 0.0))") != std::string::npos);
  std::string rel = full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}})");
  CHECK(rel.find("SDFC_EPSILON * max(t, 1.0)") != std::string::npos);
  CHECK(rel.find("t += d;") != std::string::npos);  // step scale 1 on an exact scene: no multiply
  std::string careful = full_shader(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"march": {"step_scale": 0.5}}})");
  CHECK(careful.find("t += d * 0.5;") != std::string::npos);
  CHECK(march_step_factor(MarchSettings{.step_scale = 0.8}, 2.0) == 0.4);  // a bound L > 1 divides the step
}

TEST_CASE("every normal method and effect renders alike on both paths") {
  for (const char* normals : {"forward", "central", "tetrahedral"}) {
    INFO(normals);
    Scene s = scene_from(std::string(R"({"version": 1, "root": {"op": "union", "children": [{"op": "sphere", "radius": 1},
        {"op": "plane", "offset": -1}]}, "render": {"camera": {"position": [0, 2, 5], "target": [0, 0, 0]}, "shading": "lit",
        "shadows": "soft", "ambient_occlusion": true, "fog": {"density": 0.05}, "march": {"normals": ")") + normals + R"("}}})");
    Images im = render_both(s, RenderMode::Shaded, 96, 72);
    std::size_t far_off = 0;
    for (std::size_t i = 0; i < im.gl.size(); i += 4)
      for (int c = 0; c < 3; ++c) far_off += std::abs(int(im.gl[i + c]) - int(im.cpu[i + c])) > 8;
    CHECK(far_off <= im.gl.size() / 4 / 50);
  }
}

TEST_CASE("render block errors are reported with pointers") {
  auto e = errors_of(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"shading": "normal",
      "shadows": "soft", "march": {"max_steps": 0, "normals": "sobel"}, "camera": {"fov": 200}, "fogg": {}}})");
  CHECK(has_error(e, "/render/shading", "did you mean \"normals\"?"));
  CHECK(has_error(e, "/render/march/max_steps", "a whole number from 1 to 100000"));
  CHECK(has_error(e, "/render/march/normals", "one of forward, central, tetrahedral"));
  CHECK(has_error(e, "/render/camera/fov", "out of range"));
  CHECK(has_error(e, "/render/fogg", "did you mean \"fog\"?"));
  CHECK(has_error(e, "/render", "shadows and ambient occlusion need \"shading\": \"lit\""));
}

TEST_CASE("the Shadertoy and WebGL2 full shaders draw what the glsl410 one draws") {
  // The Shadertoy code runs inside Shadertoy's prelude and main, iResolution set as Shadertoy sets
  // it. Same float arithmetic on the same driver, so the images should agree as GL and CPU do: at
  // most 1% of pixels flip between hit and miss, at most 2% are more than 8 levels apart.
  // GLSL ES 3.00 on a desktop context needs OpenGL 4.3 (ARB_ES3_compatibility); llvmpipe gives 4.5.
  REQUIRE(gl_context().major_version() * 10 + gl_context().minor_version() >= 43);
  const int w = 120, h = 90;
  for (const char* name : {"fractal.json", "bouncy_balls.json"}) {
    INFO(name);
    Scene s = scene_from(read_text(source_dir() + "/examples/" + name));
    CompileOptions o;
    o.full_shader = true;
    CompileOutput desktop = compile_scene(s, o, name);
    std::vector<unsigned char> reference = gl::ImageRenderer(gl_context(), desktop.glsl, desktop.uniforms).render(w, h);
    o.target = Target::Glsl300es;
    CompileOutput es = compile_scene(s, o, name);
    o.target = Target::Shadertoy;
    CompileOutput toy = compile_scene(s, o, name);
    std::vector<UniformInfo> toy_uniforms = {{"iResolution", "vec3", 0, "", "viewport", {double(w), double(h), 1.0}, {}, {}}};
    gl::ImageRenderer toy_renderer(gl_context(), shadertoy_prelude() + toy.glsl + shadertoy_main(), toy_uniforms);
    std::vector<unsigned char> es_image = gl::ImageRenderer(gl_context(), es.glsl, es.uniforms).render(w, h);
    std::vector<unsigned char> toy_image = toy_renderer.render(w, h);
    for (const auto* image : {&es_image, &toy_image}) {
      std::size_t far_off = 0;
      for (std::size_t i = 0; i < image->size(); i += 4) {
        bool far = false;
        for (std::size_t c = 0; c < 3; ++c) far |= std::abs(int((*image)[i + c]) - int(reference[i + c])) > 8;
        far_off += far;
      }
      CHECK(far_off <= reference.size() / 4 / 50);
    }
    // And the picture is the scene, not a blank: some pixels differ from the corner's background.
    std::size_t differs = 0;
    for (std::size_t i = 0; i < toy_image.size(); i += 4) differs += toy_image[i] != toy_image[0] || toy_image[i + 1] != toy_image[1];
    CHECK(differs > toy_image.size() / 4 / 10);

    // Issue 14: iMouse orbits the camera. At the view's centre the orbit is the render block's own
    // camera (rounding aside: the same 2% rule); a quarter of the way right turns it by a quarter
    // turn, another picture (most of the scene's pixels change).
    auto with_mouse = [&](double x, double y) {
      std::vector<UniformInfo> u = toy_uniforms;
      u.push_back({"iMouse", "vec4", 0, "", "viewport", {x, y, 0.0, 0.0}, {}, {}});
      return gl::ImageRenderer(gl_context(), shadertoy_prelude() + toy.glsl + shadertoy_main(), u).render(w, h);
    };
    auto far_from = [&](const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
      std::size_t far = 0;
      for (std::size_t i = 0; i < a.size(); i += 4) {
        bool off = false;
        for (std::size_t c = 0; c < 3; ++c) off |= std::abs(int(a[i + c]) - int(b[i + c])) > 8;
        far += off;
      }
      return far;
    };
    CHECK(far_from(with_mouse(w / 2.0, h / 2.0), toy_image) <= toy_image.size() / 4 / 50);
    CHECK(far_from(with_mouse(w * 0.75, h / 2.0), toy_image) > toy_image.size() / 4 / 10);
  }
}


// Issue 14: params animated by time ("animate"). At --time T, on the GL and the CPU path, the scene
// draws what the same scene draws with the param's default set to its value at T (the same shader
// and the same float uniform, so the same bytes); in Shadertoy's output the define of iTime draws it
// too (float arithmetic in the define against value_at's double: the 2% rule of the test above).
TEST_CASE("a param animated by time draws at --time T what its value at T draws") {
  const std::string dir = std::filesystem::temp_directory_path().string();
  auto scene_text = [](const std::string& r) {
    return R"({"version": 1, "params": {"r": {"type": "float", "default": 0.5, "min": 0.2, "max": 1.5)" + r + R"(}},
      "render": {"camera": {"position": [0, 1, 4], "target": [0, 0, 0], "fov": 45}},
      "root": {"op": "box", "half_size": [1, {"param": "r"}, 0.5]}})";
  };
  Scene animated = scene_from(scene_text(R"(, "animate": {"rate": 0.4, "mode": "bounce"})"));
  const Param& r = animated.params.at(0);
  CHECK(r.value_at(0) == 0.5);
  CHECK(r.value_at(3) == Approx(1.3).margin(1e-12));   // 0.3 + 1.2 = 1.5 into [0, 1.3] and back: 1.1 above 0.2
  CHECK(r.value_at(-1) == Approx(0.2 + 0.1).margin(1e-12));  // 0.3 - 0.4 bounces off min
  Scene wrapping = scene_from(scene_text(R"(, "animate": {"rate": 0.4})"));
  CHECK(wrapping.params.at(0).value_at(3) == Approx(0.4).margin(1e-12));  // 1.5 wraps to 0.2 in [0, 1.3]
  const std::string path = dir + "/sdfc-animated.json", still = dir + "/sdfc-animated-still.json";
  std::ofstream(path) << scene_text(R"(, "animate": {"rate": 0.4, "mode": "bounce"})");
  std::ofstream(still) << R"({"version": 1, "params": {"r": {"type": "float", "default": )" + std::to_string(r.value_at(3)) +
                              R"(, "min": 0.2, "max": 1.5}},
      "render": {"camera": {"position": [0, 1, 4], "target": [0, 0, 0], "fov": 45}},
      "root": {"op": "box", "half_size": [1, {"param": "r"}, 0.5]}})";
  for (const char* how : {"", " --cpu"}) {
    INFO("path" << how);
    RunResult a = run_sdfc("render " + path + " -o " + path + ".png --width 48 --height 36 --time 3" + how);
    RunResult b = run_sdfc("render " + still + " -o " + still + ".png --width 48 --height 36" + how);
    REQUIRE(a.exit_code == 0);
    REQUIRE(b.exit_code == 0);
    CHECK(read_text(path + ".png") == read_text(still + ".png"));
    RunResult at_zero = run_sdfc("render " + path + " -o " + path + ".0.png --width 48 --height 36" + how);
    REQUIRE(at_zero.exit_code == 0);
    CHECK(read_text(path + ".0.png") != read_text(path + ".png"));  // it moves
  }
  // Shadertoy: the param is a define of iTime.
  CompileOptions o;
  o.full_shader = true;
  o.target = Target::Shadertoy;
  CompileOutput toy = compile_scene(animated, o, "animated.json");
  REQUIRE(toy.glsl.find("#define u_r sdfc_animated(") != std::string::npos);
  const int w = 48, h = 36;
  std::vector<UniformInfo> at_three = {{"iResolution", "vec3", 0, "", "viewport", {double(w), double(h), 1.0}, {}, {}},
                                       {"iTime", "float", 0, "", "viewport", {3.0}, {}, {}}};
  std::vector<unsigned char> moved = gl::ImageRenderer(gl_context(), shadertoy_prelude() + toy.glsl + shadertoy_main(), at_three).render(w, h);
  CompileOutput still_toy = compile_scene(scene_from(read_text(still)), o, "still.json");
  std::vector<unsigned char> expected =
      gl::ImageRenderer(gl_context(), shadertoy_prelude() + still_toy.glsl + shadertoy_main(), {at_three[0]}).render(w, h);
  std::size_t far = 0;
  for (std::size_t i = 0; i < moved.size(); i += 4)
    for (std::size_t c = 0; c < 3; ++c)
      if (std::abs(int(moved[i + c]) - int(expected[i + c])) > 8) {
        ++far;
        break;
      }
  CHECK(far <= moved.size() / 4 / 50);
}

TEST_CASE("render warns where llvmpipe's loop limit may cut rays short and only there") {
  // 1,024 instances unculled: up to 1,025 loop passes per sceneSDF call (the failing test included),
  // so on llvmpipe (65,535 passes per pixel in all) a ray of more than 63 steps passes the limit
  // (spec/tolerance.md).
  nlohmann::json positions = nlohmann::json::array();
  for (int i = 0; i < 1024; ++i) positions.push_back({(i % 32) * 0.5 - 8, 0, (i / 32) * 0.5 - 8});
  nlohmann::json scene = {{"version", 1},
                          {"params", {{"spots", {{"type", "vec3_array"}, {"max_count", 1024}, {"default", positions}}}}},
                          {"root", {{"op", "instances"}, {"positions", "spots"}, {"child", {{"op", "sphere"}, {"radius", 0.2}}}}}};
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sdfc-loop-limit-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string heavy = (dir / "heavy.json").string();
  std::ofstream(heavy) << scene.dump();
  const bool llvmpipe = gl_context().is_llvmpipe();
  RunResult r = run_sdfc("render " + heavy + " --no-cull -o " + heavy + ".png --width 8 --height 8");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK((r.err.find("whose ray takes more than 63 of the march's 256 steps") != std::string::npos) == llvmpipe);
  // A light scene: no warning on any renderer.
  RunResult light = run_sdfc("render " + source_dir() + "/examples/bouncy_balls.json -o " + heavy + ".light.png --width 8 --height 8");
  INFO(light.err);
  CHECK(light.exit_code == 0);
  CHECK(light.err.find("cut short") == std::string::npos);
  std::filesystem::remove_all(dir);
}
