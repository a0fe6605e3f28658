// The generated GLSL run for real: the headless evaluator (EGL surfaceless, Mesa llvmpipe in CI)
// against known distances and against the CPU evaluator. A missing context fails these tests with
// the reason rather than skipping them: CI always has llvmpipe, so no context means a broken setup.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "driver.h"
#include "eval/eval.h"
#include "gl/context.h"
#include "gl/distance_evaluator.h"
#include "gl/image_renderer.h"
#include "support/test_util.h"

using sdfc::gl::DistanceEvaluator;
using sdfc::gl::HeadlessContext;

namespace {

// One context for the whole run: creating a context costs far more than a test, and every test
// below runs on the same thread.
HeadlessContext& context() {
  static std::string reason;
  static std::unique_ptr<HeadlessContext> ctx = HeadlessContext::create(&reason);
  INFO("no headless GL context: " << reason);
  REQUIRE(ctx != nullptr);
  return *ctx;
}

sdfc::CompileOutput compile(const std::string& json_text) {
  sdfc::CompileOptions options;  // glsl410 snippet
  return sdfc::compile_scene(sdfc::test::scene_from(json_text), options, "test.json");
}

std::vector<glm::vec3> to_float(const std::vector<glm::dvec3>& points) {
  std::vector<glm::vec3> out;
  for (const auto& p : points) out.emplace_back(p);
  return out;
}

// Braced so it reads the same whatever vector type the CPU evaluator takes.
float cpu_distance(const sdfc::Evaluator<float>& cpu, const glm::vec3& p) { return cpu.distance({p.x, p.y, p.z}); }

const char* const kSphere = R"({"version":1,"root":{"op":"sphere","radius":1}})";

}  // namespace

TEST_CASE("a surfaceless context reports its renderer and OpenGL 4.1 or later") {
  HeadlessContext& ctx = context();
  INFO("renderer: " << ctx.renderer() << ", version: " << ctx.version());
  CHECK_FALSE(ctx.renderer().empty());
  CHECK_FALSE(ctx.version().empty());
  CHECK((ctx.major_version() > 4 || (ctx.major_version() == 4 && ctx.minor_version() >= 1)));
  // GL_VERSION starts "major.minor", and must agree with the integer queries.
  CHECK(ctx.version().rfind(std::to_string(ctx.major_version()) + "." + std::to_string(ctx.minor_version()), 0) == 0);
}

TEST_CASE("a unit sphere gives length(p) - 1 at known points") {
  sdfc::CompileOutput out = compile(kSphere);
  DistanceEvaluator gpu(context(), out.glsl, out.uniforms);
  std::vector<glm::vec3> points = {{0, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 0, 2}, {2, 2, 1}, {-4, 0, 0},
                                   {0, 2.4f, -3.2f}, {0.5f, 0.5f, 0.5f}, {1e-3f, 0, 0}};
  for (const auto& p : sdfc::test::random_points(11, 500, 2.3)) points.emplace_back(p);  // |p| <= 2.3·√3 < 4
  std::vector<float> d = gpu.evaluate(points);
  REQUIRE(d.size() == points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::dvec3 p(points[i]);
    const double expected = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) - 1.0;
    INFO("p = (" << p.x << ", " << p.y << ", " << p.z << ")");
    // GLSL's length is a float dot product and sqrt, correct to a few ulp; at |p| <= 4 a float ulp
    // is at most 4.8e-7, so 1e-6 allows about two ulp and still catches any wrong formula.
    CHECK(std::fabs(static_cast<double>(d[i]) - expected) <= 1e-6);
  }
  CHECK(d[0] == -1.0f);  // length(0) is exactly 0
  CHECK(d[1] == 0.0f);   // and length of a unit axis exactly 1
}

TEST_CASE("every example agrees with the CPU evaluator in float") {
  const auto points = to_float(sdfc::test::random_points(2024, 20000, 6.0));
  for (const auto& path : sdfc::test::example_paths()) {
    SECTION(sdfc::base_name(path)) {
      sdfc::CompileOutput out = compile(sdfc::test::read_text(path));
      DistanceEvaluator gpu(context(), out.glsl, out.uniforms);
      const std::vector<float> d = gpu.evaluate(points);
      REQUIRE(d.size() == points.size());
      sdfc::Evaluator<float> cpu(out.module);
      std::size_t bad = 0, non_finite = 0;
      double worst = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const float expected = cpu_distance(cpu, points[i]);
        if (!std::isfinite(d[i])) {
          if (++non_finite <= 3) UNSCOPED_INFO("non-finite " << d[i] << " at point " << i);
          continue;
        }
        // GLSL's float built-ins (sqrt, sin, pow, ...) may differ from the CPU's by a few ulp, and
        // that grows through a scene's arithmetic; 1e-4 relative is loose for that but far tighter
        // than any real emission bug. The precise tolerance policy is set separately.
        const double diff = std::fabs(static_cast<double>(d[i]) - static_cast<double>(expected)) /
                            std::max(1.0, std::fabs(static_cast<double>(expected)));
        worst = std::max(worst, diff);
        if (!(diff <= 1e-4) && ++bad <= 3)
          UNSCOPED_INFO("point " << i << " (" << points[i].x << ", " << points[i].y << ", " << points[i].z
                                 << "): GL " << d[i] << ", CPU " << expected);
      }
      INFO(path << ": worst relative difference " << worst);
      CHECK(non_finite == 0);
      CHECK(bad == 0);
    }
  }
}

TEST_CASE("overriding a param uniform changes the distance") {
  sdfc::CompileOutput out =
      compile(R"({"version":1,"params":{"r":{"type":"float","default":1,"min":0,"max":5}},)"
              R"("root":{"op":"sphere","radius":{"param":"r"}}})");
  DistanceEvaluator gpu(context(), out.glsl, out.uniforms);
  const std::vector<glm::vec3> points = {{0, 0, 0}, {3, 0, 0}};
  std::vector<float> before = gpu.evaluate(points);
  CHECK(before == std::vector<float>{-1.0f, 2.0f});  // the default, set from UniformInfo
  REQUIRE(gpu.set_uniform_values("u_r", {2.0f}));
  std::vector<float> after = gpu.evaluate(points);
  CHECK(after == std::vector<float>{-2.0f, 1.0f});
  CHECK_THROWS_AS(gpu.set_uniform_values("u_no_such_uniform", {1.0f}), std::invalid_argument);
  CHECK_THROWS_AS(gpu.set_uniform_values("u_r", {1.0f, 2.0f}), std::invalid_argument);
}

TEST_CASE("the bouncy balls array is uploaded from the defaults") {
  const std::string path = sdfc::test::source_dir() + "/examples/bouncy_balls.json";
  sdfc::CompileOutput out = compile(sdfc::test::read_text(path));
  const auto balls = std::find_if(out.uniforms.begin(), out.uniforms.end(),
                                  [](const sdfc::UniformInfo& u) { return u.name == "u_balls"; });
  REQUIRE(balls != out.uniforms.end());
  REQUIRE(balls->array_size == 64);
  REQUIRE(balls->default_value.size() == 40 * 3);
  DistanceEvaluator gpu(context(), out.glsl, out.uniforms);
  // Centres of the first and the last active ball: with the array left at zero both would read as
  // one ball at the origin, and with the count left at zero the field would be 1e30 everywhere.
  const std::vector<double>& c = balls->default_value;
  const std::vector<glm::vec3> points = {glm::dvec3(c[0], c[1], c[2]), glm::dvec3(c[117], c[118], c[119])};
  sdfc::Evaluator<float> cpu(out.module);
  std::vector<float> d = gpu.evaluate(points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    CHECK(d[i] < 0.0f);
    CHECK(d[i] == Approx(cpu_distance(cpu, points[i])).margin(1e-5));
  }
  // With one ball active the smooth union meets only the 1e30 start value, which it leaves alone:
  // the distance at ball 0's centre is exactly minus its radius.
  REQUIRE(gpu.set_uniform_values("sdfc_count_balls", {1.0f}));
  CHECK(gpu.evaluate({points[0]})[0] == -0.5f);
}

TEST_CASE("batches larger than one draw come back in order") {
  // A snippet that returns a distinct, exactly representable value per point shows any reordering,
  // dropped or duplicated point across the chunk boundary.
  DistanceEvaluator gpu(context(), "float sceneSDF(vec3 p) { return p.x * 4096.0 + p.y; }\n", {});
  // Past one chunk even on a driver whose texture limits make chunks smaller than 1024x1024.
  const std::size_t n = std::max<std::size_t>(1024 * 1024, gpu.chunk_points()) + 7;
  REQUIRE(n > gpu.chunk_points());
  std::vector<glm::vec3> points(n);
  for (std::size_t i = 0; i < n; ++i)
    points[i] = {static_cast<float>(i / 4096), static_cast<float>(i % 4096), 0.0f};
  std::vector<float> d = gpu.evaluate(points);
  REQUIRE(d.size() == n);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (d[i] != static_cast<float>(i) && ++wrong <= 3) UNSCOPED_INFO("point " << i << " came back as " << d[i]);
  CHECK(wrong == 0);

  // The same sphere field in one call and in small calls: chunking changes nothing.
  sdfc::CompileOutput out = compile(kSphere);
  DistanceEvaluator sphere(context(), out.glsl, out.uniforms);
  std::vector<glm::vec3> spread(n);
  for (std::size_t i = 0; i < n; ++i) spread[i] = {std::sin(static_cast<float>(i)) * 3.0f, 0.5f, 0.25f};
  std::vector<float> whole = sphere.evaluate(spread);
  std::vector<glm::vec3> tail(spread.end() - 7, spread.end());
  std::vector<float> tail_only = sphere.evaluate(tail);
  CHECK(std::vector<float>(whole.end() - 7, whole.end()) == tail_only);
}

TEST_CASE("distances come back bit-exact with NaN and Inf included") {
  DistanceEvaluator gpu(context(), "float sceneSDF(vec3 p) { return p.x; }\n", {});
  const float inf = std::numeric_limits<float>::infinity();
  // Subnormals are left out: a driver may flush them to zero (llvmpipe sets FTZ/DAZ), which is the
  // shader's arithmetic, not the evaluator's transport.
  std::vector<glm::vec3> points = {{inf, 0, 0}, {-inf, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0},
                                   {std::numeric_limits<float>::max(), 0, 0},
                                   {std::numeric_limits<float>::min(), 0, 0}, {-0.0f, 0, 0}};
  std::uint32_t bits = 0x3f800001u;  // pseudo-random normal floats of either sign
  for (int i = 0; i < 1000; ++i) {
    bits = bits * 1664525u + 1013904223u;
    std::uint32_t b = (bits & 0x807fffffu) | ((1u + (bits >> 23) % 253u) << 23);
    points.push_back({std::bit_cast<float>(b), 1.0f, 2.0f});
  }
  std::vector<float> d = gpu.evaluate(points);
  REQUIRE(d.size() == points.size());
  CHECK(d[0] == inf);
  CHECK(d[1] == -inf);
  CHECK(std::isnan(d[2]));
  for (std::size_t i = 3; i < points.size(); ++i) {
    INFO("point " << i);
    CHECK(std::bit_cast<std::uint32_t>(d[i]) == std::bit_cast<std::uint32_t>(points[i].x));
  }
}

TEST_CASE("a GLSL error throws with the driver's info log and the numbered source") {
  const std::string bad = "float sceneSDF(vec3 p) { return undeclared_name * length(p); }\n";
  try {
    DistanceEvaluator gpu(context(), bad, {});
    FAIL("the broken snippet compiled");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    INFO(what);
    const std::size_t source_at = what.find("\nsource:\n");
    REQUIRE(source_at != std::string::npos);
    const std::string log = what.substr(0, source_at), source = what.substr(source_at);
    CHECK(log.find("fragment shader failed to compile") != std::string::npos);
    // The driver's log names the identifier (the source listing would too, so only the log counts).
    CHECK(log.find("undeclared_name") != std::string::npos);
    CHECK(source.find("   1  #version 410 core") != std::string::npos);
    CHECK(source.find("   2  float sceneSDF") != std::string::npos);  // the snippet follows #version
  }
  // The context survives a failed compile.
  sdfc::CompileOutput out = compile(kSphere);
  DistanceEvaluator gpu(context(), out.glsl, out.uniforms);
  CHECK(gpu.evaluate({{0, 0, 0}})[0] == -1.0f);
}
