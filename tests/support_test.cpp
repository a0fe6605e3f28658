#include <catch2/catch.hpp>
#include <cstdlib>
#include <cstring>
#include <random>

#include "support/diagnostics.h"
#include "support/float_format.h"

using namespace sdfc;

TEST_CASE("glsl_float round-trips every float it prints") {
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::uint32_t> bits;
  for (int i = 0; i < 200000; ++i) {
    std::uint32_t b = bits(rng);
    float f;
    std::memcpy(&f, &b, sizeof f);
    if (!std::isfinite(f)) continue;
    std::string s = glsl_float(f);
    REQUIRE(std::strtof(s.c_str(), nullptr) == f);
    REQUIRE(s.find_first_of(".e") != std::string::npos);  // a float literal, never an int
  }
}

TEST_CASE("glsl_float prints the shortest spelling") {
  CHECK(glsl_float(1.0f) == "1.0");
  CHECK(glsl_float(0.1f) == "0.1");
  CHECK(glsl_float(-2.5f) == "-2.5");
  CHECK(glsl_float(1e30f) == "1e+30");
  CHECK(glsl_float(16777216.0f) == "16777216.0");
  CHECK_THROWS_AS(glsl_float(INFINITY), InternalError);
}

TEST_CASE("did_you_mean suggests only close names") {
  CHECK(did_you_mean("sphear", {"sphere", "box"}) == "sphere");
  CHECK(did_you_mean("chidlren", {"child", "children"}) == "children");
  CHECK(did_you_mean("zzzzzz", {"sphere", "box"}).empty());
}

TEST_CASE("diagnostics format as FILE:POINTER: error: message (allowed)") {
  DiagnosticSink sink("scene.json");
  sink.error("/nodes/a/radius", "radius -1 is out of range", "radius must be >= 0");
  CHECK(sink.format_all() == "scene.json:/nodes/a/radius: error: radius -1 is out of range (radius must be >= 0)\n");
  CHECK(pointer_join("/a", "b/c~d") == "/a/b~1c~0d");
}
