// Local Lipschitz factors (issue 28, passes/local_factors.cpp and fold_stretch.cpp): a factor above 1
// is divided out under the hard booleans above the part it arises in, so it no longer reaches the
// root; stretches fold into the kinds closed under them; the surface never moves; what still costs
// is reported and warned about; and the shader keeps to its reference on graphs with factors under
// hard and smooth booleans.
#include <catch2/catch.hpp>

#include "check/random_scene.h"
#include "check/sample_points.h"
#include "render/cpu_renderer.h"
#include "support/gl_fixture.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {

std::string colonnade_path() { return source_dir() + "/tests/scenes/colonnade.json"; }

std::size_t count_kind(const Module& m, KindId k) {
  std::size_t n = 0;
  for (const auto& node : m.nodes()) n += node.is_shape && node.kind() == k;
  return n;
}

// The signs of the scene as written (lower_graph) and as lowered must agree wherever the written
// value is clear of zero by more than float could move it: dividing and folding keep the surface.
void require_same_surface(const Scene& s, const std::vector<glm::dvec3>& points) {
  const Module written_ir = lower_graph(s), lowered_ir = lower_scene(s);  // the evaluators keep references
  Evaluator<double> written(written_ir), lowered(lowered_ir);
  std::size_t compared = 0;
  for (const auto& p : points) {
    const double a = written.distance_at(p), b = lowered.distance_at(p);
    if (std::fabs(a) < 1e-9) continue;
    ++compared;
    INFO("at " << p.x << ", " << p.y << ", " << p.z << ": written " << a << ", lowered " << b);
    REQUIRE((a > 0) == (b > 0));
  }
  CHECK(compared > points.size() / 2);
}

}  // namespace

TEST_CASE("a stretched part under a union no longer raises the scene's factor") {
  const Scene s = scene_from(read_text(colonnade_path()));
  // The stretch of [4, 1, 0.6] has factor 4 / 0.6: the whole scene's, as written.
  CHECK(scene_lipschitz(lower_graph(s)) == Approx(4.0 / 0.6).epsilon(1e-12));
  const Module m = optimize(lower_scene(s));
  CHECK(scene_lipschitz(m) == 1.0);
  REQUIRE(count_kind(m, KindId::Divide) == 1);
  const auto sites = factor_sites(m);
  REQUIRE(sites.size() == 1);
  CHECK(m.node(sites[0].node).kind() == KindId::Stretch);
  CHECK(sites[0].factor == Approx(4.0 / 0.6).epsilon(1e-12));
  CHECK(sites[0].divided_at.size() == 1);
  CHECK_FALSE(sites[0].reaches_root);
  require_same_surface(s, random_points(3, 4000, 8.0));
}

TEST_CASE("far from a divided part the value is its box's distance") {
  // 40 units up the y axis (the prism's axis, where the stretch is 1) the divided value is the
  // distance to the part's box, 39, where child / L alone gives 39 x 4 / 6.67 = 23.4.
  const Scene s = scene_from(R"({"version": 1, "root": {"op": "union", "children": [
      {"op": "translate", "offset": [30, 0, 0], "child": {"op": "sphere", "radius": 1}},
      {"op": "stretch", "factor": [4, 1, 0.6], "child": {"op": "tri_prism", "radius": 1, "half_height": 1}}]}})");
  const Module m = optimize(lower_scene(s));
  Evaluator<double> e(m);
  const double far = e.distance_at({0, 40, 0});
  const Bounds box = shape_bounds(m)[m.node(m.root).kids[1]];
  CHECK(far == Approx(40.0 - box.hi[1]).epsilon(1e-12));
  // Near the part, inside its box, it is child / L: nearer zero than the stretched field.
  const Module written_ir = lower_graph(s);
  Evaluator<double> written(written_ir);
  const double near = e.distance_at({0, 0.2, 0.3}), stretched = written.distance_at({0, 0.2, 0.3});
  // (The factor is stored as the float at or above 4 / 0.6: a relative 6e-8 at most.)
  CHECK(std::fabs(near) == Approx(std::fabs(stretched) * 0.6 / 4.0).epsilon(1e-7));
}

TEST_CASE("stretches fold into the kinds closed under them") {
  struct Case {
    const char* child;
    const char* factor;
    KindId becomes;
  };
  const Case cases[] = {
      {R"({"op": "box", "half_size": [1, 0.5, 0.25]})", "[3, 1, 0.5]", KindId::Box},
      {R"({"op": "sphere", "radius": 1})", "[0.6, 1.3, 0.6]", KindId::Ellipsoid},
      {R"({"op": "ellipsoid", "radii": [1, 2, 1]})", "[2, 1, 3]", KindId::Ellipsoid},
      {R"({"op": "capped_cylinder", "half_height": 1, "radius": 0.5})", "[2, 5, 2]", KindId::CappedCylinder},
      {R"({"op": "hex_prism", "radius": 0.5, "half_height": 1})", "[0.5, 3, 0.5]", KindId::HexPrism},
      {R"({"op": "round_box", "half_size": 1, "radius": 0.1})", "[2, 2, 2]", KindId::Scale},
      // Through a translate and a union: each child folds.
      {R"({"op": "union", "children": [{"op": "box", "half_size": 1},
          {"op": "translate", "offset": [2, 0, 0], "child": {"op": "box", "half_size": 0.5}}]})", "[3, 1, 2]", KindId::Union},
  };
  for (const auto& c : cases) {
    const std::string json = std::string(R"({"version": 1, "root": {"op": "stretch", "factor": )") + c.factor + ", \"child\": " + c.child + "}}";
    INFO(json);
    const Scene s = scene_from(json);
    const Module m = optimize(lower_scene(s));
    CHECK(count_kind(m, KindId::Stretch) == 0);
    CHECK(m.node(m.root).kind() == c.becomes);
    CHECK(scene_lipschitz(m) == 1.0);
    require_same_surface(s, random_points(5, 3000, 4.0));
  }
  // A stretched box is the box with the stretched half sizes, exactly.
  const Module folded_ir = lower_scene(scene_from(R"({"version": 1, "root": {"op": "stretch", "factor": [3, 1, 0.5],
      "child": {"op": "box", "half_size": [1, 0.5, 0.25]}}})"));
  const Module box_ir = lower_scene(scene_from(R"({"version": 1, "root": {"op": "box", "half_size": [3, 0.5, 0.125]}})"));
  Evaluator<double> folded(folded_ir), box(box_ir);
  for (const auto& p : random_points(6, 500, 5.0)) CHECK(folded.distance_at(p) == box.distance_at(p));
  // Not closed: a prism stretched across its section unequally stays a stretch (and is divided).
  const Module kept = optimize(lower_scene(scene_from(R"({"version": 1, "root": {"op": "stretch", "factor": [4, 1, 0.6],
      "child": {"op": "tri_prism", "radius": 1, "half_height": 1}}})")));
  CHECK(count_kind(kept, KindId::Stretch) == 1);
}

TEST_CASE("under a blend or an offset the subtree keeps its factor and is divided above it") {
  // The smooth union reads its children's values: dividing the stretch inside it would change the
  // blend's shape, so the divide is above the smooth union, under the hard union.
  const Scene s = scene_from(R"({"version": 1, "root": {"op": "union", "children": [
      {"op": "sphere", "radius": 0.5},
      {"op": "translate", "offset": [3, 0, 0], "child": {"op": "smooth_union", "k": 0.3, "children": [
        {"op": "stretch", "factor": [4, 1, 0.6], "child": {"op": "tri_prism", "radius": 1, "half_height": 1}},
        {"op": "sphere", "radius": 0.7}]}}]}})");
  const Module m = optimize(lower_scene(s));
  CHECK(scene_lipschitz(m) == 1.0);
  REQUIRE(count_kind(m, KindId::Divide) == 1);
  for (const auto& n : m.nodes())
    if (n.is_shape && n.kind() == KindId::Divide) CHECK(m.node(n.kids[0]).kind() == KindId::Translate);
  const auto sites = factor_sites(m);
  REQUIRE(sites.size() == 1);
  REQUIRE(sites[0].kept_by != kNoNode);
  CHECK(m.node(sites[0].kept_by).kind() == KindId::SmoothUnion);
  require_same_surface(s, random_points(7, 4000, 5.0));

  // A node shared between a hard union and a round is written twice: divided under the union,
  // as it was under the round (where dividing would shrink the rounding).
  const Scene shared = scene_from(R"({"version": 1, "root": {"op": "union", "children": [
      {"op": "round", "radius": 0.2, "child": {"op": "union", "children": [
        {"op": "stretch", "factor": [4, 1, 0.6], "child": {"op": "tri_prism", "radius": 1, "half_height": 1}}, {"op": "sphere", "radius": 0.1}]}},
      {"op": "translate", "offset": [0, 5, 0], "child": {"op": "union", "children": [
        {"op": "stretch", "factor": [4, 1, 0.6], "child": {"op": "tri_prism", "radius": 1, "half_height": 1}}, {"op": "sphere", "radius": 0.1}]}}]}})");
  const Module sm = lower_scene(shared);
  CHECK(scene_lipschitz(sm) == 1.0);
  CHECK(count_kind(sm, KindId::Divide) == 2);  // one above the round, one inside the translated union
  require_same_surface(shared, random_points(8, 4000, 6.0));
}

TEST_CASE("a factor that reaches the root is warned about and named") {
  // A stretch under a round at the root: nothing above it can divide it.
  const char* reaching = R"({"version": 1, "root": {"op": "round", "radius": 0.1,
      "child": {"op": "stretch", "factor": [4, 1, 0.6], "child": {"op": "tri_prism", "radius": 1, "half_height": 1}}}})";
  DiagnosticSink sink("t.json");
  Scene s;
  REQUIRE(load_scene_text(reaching, sink, s));
  const std::string text = sink.format_all();
  INFO(text);
  CHECK(text.find("t.json:/root/child: warning: this stretch's Lipschitz factor 6.666666666666667 reaches the root") != std::string::npos);
  CHECK(text.find("the round at /root above it reads its value") != std::string::npos);
  // Under a union it is divided there, and nothing is said.
  DiagnosticSink quiet("t.json");
  REQUIRE(load_scene_text(read_text(colonnade_path()), quiet, s));
  CHECK(quiet.format_all().find("Lipschitz") == std::string::npos);
  // A factor of 2 or less reaching the root costs at most half the steps: no warning.
  DiagnosticSink small("t.json");
  REQUIRE(load_scene_text(R"({"version": 1, "root": {"op": "stretch", "factor": [2, 1, 1],
      "child": {"op": "tri_prism", "radius": 1, "half_height": 1}}})", small, s));
  CHECK(small.format_all().find("Lipschitz") == std::string::npos);
}

TEST_CASE("compile --stats lists each factor and where it is divided") {
  RunResult r = run_sdfc("compile " + colonnade_path() + " --stats -o " + scratch_file("colonnade.glsl"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("Lipschitz bound of the scene: 1\n") != std::string::npos);
  CHECK(r.err.find("Lipschitz factors above 1:\n  /root/children/4/child/child (stretch): 6.666666666666667, divided at /root/children/4\n") !=
        std::string::npos);
}

TEST_CASE("the shader keeps to its reference with factors under hard and smooth booleans") {
  // Stretch, displace, twist and bend under a union, a subtraction, an intersection and a smooth
  // union, shared between them: the divides, their boxes and the blends as the check holds them.
  const Scene s = scene_from(R"({"version": 1, "root": {"op": "union", "children": [
      {"op": "subtraction", "children": [
        {"op": "stretch", "factor": [4, 1, 0.6], "child": {"op": "tri_prism", "radius": 1, "half_height": 1}},
        {"op": "displace", "amplitude": 0.1, "frequency": 5, "child": {"op": "sphere", "radius": 0.6}}]},
      {"op": "translate", "offset": [0, 3, 0], "child": {"op": "smooth_union", "k": 0.4, "children": [
        {"op": "twist", "rate": 60, "radius": 0.8, "child": {"op": "box", "half_size": [0.5, 1.2, 0.3]}},
        {"op": "translate", "offset": [1, 0, 0], "child": {"op": "sphere", "radius": 0.5}}]}},
      {"op": "translate", "offset": [0, -3, 0], "child": {"op": "intersection", "children": [
        {"op": "bend", "rate": 25, "radius": 1.5, "child": {"op": "box", "half_size": [1.2, 0.3, 0.3]}},
        {"op": "sphere", "radius": 1.3}]}}]}})");
  CompileOutput out = gl::compile_for_check(s);
  REQUIRE(count_kind(out.module, KindId::Divide) >= 3);
  const PointSet pts = check_points(out.module, 20000, 3);
  const gl::ShaderCheck r = gl::check_compiled(gl_context(), out, pts.points);
  INFO(r.text());
  CHECK(r.ok());
  CHECK(r.shader.compared() > 10000);

  // Random graphs (the generator nests every kind, the deformations and divide among them, under
  // hard and smooth booleans): each holds its shader to the reference, and no graph's lowering
  // raises its factor above the written graph's.
  int with_divides = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Scene g = scene_from(random_scene(seed).dump());
    INFO("seed " << seed);
    const Module lowered = lower_scene(g);
    CHECK(scene_lipschitz(lowered) <= scene_lipschitz(lower_graph(g)) * (1 + 1e-9));
    with_divides += count_kind(lowered, KindId::Divide) > 0;
    // As `sdfc fuzz` checks each graph: its points, its comparisons (colours included).
    const gl::FuzzOutcome f = gl::fuzz_graph(gl_context(), seed, 2000, false);
    INFO(f.failure);
    CHECK(f.ok);
  }
  CHECK(with_divides >= 3);  // the graphs compared divided parts, not only undivided ones
}

TEST_CASE("rays that never come near a divided part take the steps they take without it") {
  // The colonnade with and without its pediment's stretch ([1, 1, 1]: the prism itself): issue 28's
  // target is at most 1.5 times the steps per pixel with it (5.6 times with the scene's factor).
  // Steps are deterministic on the CPU twin, so this is a count, not a timing.
  const std::string text = read_text(colonnade_path());
  std::string plain = text;
  plain.replace(plain.find("\"default\": [4, 1, 0.6]"), 22, "\"default\": [1, 1, 1]");
  render::CpuRenderStats with, without;
  std::vector<render::PixelGeometry> g_with, g_without;
  render::CpuRenderOptions o;
  o.geometry = &g_with;
  const Scene a = scene_from(text), b = scene_from(plain);
  render::render_cpu(optimize(lower_scene(a)), a.render_settings, RenderMode::Heatmap, 80, 60, o, &with);
  o.geometry = &g_without;
  render::render_cpu(optimize(lower_scene(b)), b.render_settings, RenderMode::Heatmap, 80, 60, o, &without);
  INFO("steps per pixel: " << with.mean_steps << " with the stretch, " << without.mean_steps << " without");
  CHECK(with.mean_steps <= 1.5 * without.mean_steps);
  // The bottom rows see the floor in front of the colonnade, far from the pediment: the same steps.
  std::size_t same = 0, bottom = 0;
  for (std::size_t i = g_with.size() - 80 * 10; i < g_with.size(); ++i, ++bottom) same += g_with[i].steps == g_without[i].steps;
  CHECK(same == bottom);
}

TEST_CASE("ambient occlusion reads a divided part's value over its gradient") {
  // A floor divided by 4 (a plane has no box: its value is y / 4 everywhere) seen from above with
  // occlusion: value / |gradient| is y again, so the image is the undivided floor's, where the
  // divided value alone would read as occluded (1 - 3 x 0.75 x 0.27: a third of the light).
  const std::string render = R"("render": {"camera": {"position": [0, 3, 2], "target": [0, 0, 0]}, "shading": "lit",
      "ambient": 0.8, "ambient_occlusion": true, "lights": [{"direction": [0, 1, 0], "intensity": 0.2}]})";
  const Scene divided = scene_from(R"({"version": 1, )" + render + R"(, "root": {"op": "divide", "factor": 4,
      "child": {"op": "plane", "normal": [0, 1, 0], "offset": 0}}})");
  const Scene plain = scene_from(R"({"version": 1, )" + render + R"(, "root": {"op": "plane", "normal": [0, 1, 0], "offset": 0}})");
  const auto a = render::render_cpu(optimize(lower_scene(divided)), divided.render_settings, RenderMode::Shaded, 32, 24);
  const auto b = render::render_cpu(optimize(lower_scene(plain)), plain.render_settings, RenderMode::Shaded, 32, 24);
  REQUIRE(a.size() == b.size());
  int worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
  CHECK(worst <= 2);  // the gradient by differences of 1e-3 is 1/4 to about 1e-4 relative
  // The shader reads the slope only where the field has a divide: the plain floor pays nothing.
  CompileOptions o;
  o.full_shader = true;
  CHECK(compile_scene(divided, o, "t.json").glsl.find("sceneSDF(p + h * n) / slope") != std::string::npos);
  CHECK(compile_scene(plain, o, "t.json").glsl.find("slope") == std::string::npos);
}
