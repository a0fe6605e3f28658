// Every example compiles for every target, as a snippet and as a full shader, and glslang accepts
// it (compile_scene validates in process and throws on a rejection); Vulkan also yields SPIR-V.
#include <catch2/catch.hpp>

#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

TEST_CASE("every example compiles and validates for every target") {
  auto paths = example_paths();
  REQUIRE(paths.size() == 9);  // a missing or stray file is caught here
  for (const auto& path : paths) {
    DiagnosticSink sink(path);
    Scene s;
    REQUIRE(load_scene_file(path, sink, s));
    CHECK(sink.all().empty());  // no warnings either
    for (Target t : {Target::Glsl410, Target::Glsl300es, Target::Vulkan450}) {
      for (bool full : {false, true}) {
        INFO(path << " " << target_name(t) << (full ? " full shader" : " snippet"));
        CompileOptions o;
        o.target = t;
        o.full_shader = full;
        o.spirv = t == Target::Vulkan450;
        CompileOutput out;
        REQUIRE_NOTHROW(out = compile_scene(s, o, base_name(path)));
        CHECK(out.glsl.find("float sceneSDF(vec3 p)") != std::string::npos);
        if (o.spirv) CHECK(out.spirv.at(0) == 0x07230203u);
      }
    }
  }
}

TEST_CASE("the fractal example matches the seed report's construction") {
  Scene s = scene_from(read_text(source_dir() + "/examples/fractal.json"));
  Module m = optimize(lower_scene(s));
  Evaluator<double> e(m);
  // Above the box, the floor and the box top decide: the box top is at y = 8.
  CHECK(e.distance({0.5, 9.0, 0.5}) == Approx(1.0).margin(1e-12));
  // The cube's centre column is hollowed by the first repetition (period 4, half size 1, cell centre at 0).
  CHECK(e.distance({0.0, 4.0, 0.0}) > 0.0);
  // Below the floor at y = -1.1.
  CHECK(e.distance({20.0, -2.1, 20.0}) == Approx(-1.0).margin(1e-12));
}

TEST_CASE("the bouncy balls example places 40 smoothly merged spheres") {
  Scene s = scene_from(read_text(source_dir() + "/examples/bouncy_balls.json"));
  REQUIRE(s.params[0].default_value.size() == 40 * 3);
  Module m = optimize(lower_scene(s));
  Evaluator<double> e(m);
  for (std::size_t i = 0; i < 40; ++i) {
    const auto& d = s.params[0].default_value;
    CHECK(e.distance({d[3 * i], d[3 * i + 1], d[3 * i + 2]}) < -0.5 + 1e-9);  // at least a ball's depth inside
  }
}
