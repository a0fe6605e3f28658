// The IR: hash-consing, provenance, topological order, lowering of iterate and params.
#include <catch2/catch.hpp>

#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

TEST_CASE("equal nodes are one node") {
  Module m;
  NodeId a = m.constant_float(1.5, "/a");
  NodeId b = m.constant_float(1.5, "/b");
  CHECK(a == b);
  CHECK(m.provenance(a) == "/a");  // the first place keeps its pointer
  NodeId c = m.constant_float(-0.0, "/c");
  NodeId d = m.constant_float(0.0, "/d");
  CHECK(c != d);  // constants are compared by bit pattern
}

TEST_CASE("a subtree written twice in the scene is lowered once") {
  Scene s = scene_from(R"({"version": 1, "root": {"op": "union", "children": [
      {"op": "translate", "offset": [1, 0, 0], "child": {"op": "sphere", "radius": 1}},
      {"op": "translate", "offset": [1, 0, 0], "child": {"op": "sphere", "radius": 1}},
      {"op": "translate", "offset": [-1, 0, 0], "child": {"op": "sphere", "radius": 1}}]}})");
  Module m = lower_scene(s);
  std::size_t spheres = 0, translates = 0;
  for (const auto& n : m.nodes()) {
    spheres += n.is_shape && n.kind() == KindId::Sphere;
    translates += n.is_shape && n.kind() == KindId::Translate;
  }
  CHECK(spheres == 1);
  CHECK(translates == 2);
  CHECK(m.node(m.root).kids.size() == 3);  // the union still lists its children as written
}

TEST_CASE("named nodes make a DAG shared in the IR") {
  Scene s = scene_from(R"({"version": 1, "nodes": {"ball": {"op": "sphere", "radius": 0.5}},
      "root": {"op": "union", "children": ["ball", {"op": "translate", "offset": [2, 0, 0], "child": "ball"}]}})");
  Module m = lower_scene(s);
  const Node& translate = m.node(m.node(m.root).kids[1]);
  CHECK(translate.kids[0] == m.node(m.root).kids[0]);
  CHECK(m.provenance(translate.kids[0]) == "/nodes/ball");
}

TEST_CASE("children come before parents and verify_module accepts lowered IR") {
  for (const auto& path : example_paths()) {
    DiagnosticSink sink(path);
    Scene s;
    REQUIRE(load_scene_file(path, sink, s));
    Module m = lower_scene(s);
    for (NodeId id = 0; id < m.size(); ++id) {
      for (NodeId k : m.node(id).kids) CHECK(k < id);
      for (NodeId a : m.node(id).args) CHECK(a < id);
    }
    CHECK_NOTHROW(verify_module(m, "test"));
  }
}

TEST_CASE("verify_module catches a broken module") {
  Module m;
  NodeId r = m.constant_float(1.0, "");
  Node sphere;
  sphere.is_shape = true;
  sphere.op = static_cast<std::uint16_t>(KindId::Sphere);
  sphere.args = {r, r};  // a sphere has one arg
  m.root = m.add(sphere, "");
  CHECK_THROWS_WITH(verify_module(m, "test"), Catch::Contains("wrong number of args"));
}

TEST_CASE("iterate expands into count combinations of the scaled body") {
  Scene s = scene_from(R"({"version": 1, "root": {"op": "iterate", "count": 3, "scale": 0.5, "combine": "subtraction",
      "base": {"op": "box", "half_size": 4}, "body": {"op": "sphere", "radius": 1}}})");
  Module m = optimize(lower_scene(s));
  const Node& root = m.node(m.root);
  REQUIRE(root.kind() == KindId::Subtraction);
  Evaluator<double> e(m);
  CHECK(e.distance({0, 0, 0}) == Approx(1.0));  // inside all three spheres: max(box, -1, -0.5, -0.25)
  CHECK(print_module(m, false).find("scale") != std::string::npos);
  Scene zero = scene_from(R"({"version": 1, "root": {"op": "iterate", "count": 0,
      "base": {"op": "box", "half_size": 4}, "body": {"op": "sphere", "radius": 1}}})");
  Module mz = optimize(lower_scene(zero));
  CHECK(mz.node(mz.root).kind() == KindId::Box);
}

TEST_CASE("static params are folded into constants and others become uniforms") {
  Scene s = scene_from(R"({"version": 1, "params": {
      "a": {"type": "float", "default": 2, "static": true},
      "b": {"type": "float", "default": 1, "min": 0, "max": 3}},
      "root": {"op": "union", "children": [{"op": "sphere", "radius": {"param": "a"}}, {"op": "sphere", "radius": {"param": "b"}}]}})");
  std::string ir = print_module(lower_scene(s), false);
  CHECK(ir.find("const float (2)") != std::string::npos);
  CHECK(ir.find("uniform float $b") != std::string::npos);
  CHECK(ir.find("$a") == std::string::npos);
}

TEST_CASE("the IR printer shows ops and args and children and provenance") {
  Scene s = scene_from(R"({"version": 1, "root": {"op": "translate", "offset": [1, 2, 3], "child": {"op": "sphere", "radius": 1}}})");
  std::string ir = print_module(lower_scene(s));
  CHECK(ir ==
        "%0 = const vec3 (1, 2, 3)                                 ; /root/offset\n"
        "%1 = const float (1)                                      ; /root/child/radius\n"
        "%2 = sphere radius=%1                                     ; /root/child\n"
        "%3 = translate offset=%0 [%2]                             ; /root\n"
        "root = %3\n");
}
