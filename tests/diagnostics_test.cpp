// One test per kind of bad input (spec/diagnostics.md): each must be rejected with a JSON pointer
// (or line:column), a message and what is allowed — never a crash, a hang or a silent acceptance.
#include <catch2/catch.hpp>

#include "support/float_format.h"
#include "support/test_util.h"

using namespace sdfc;
using namespace sdfc::test;

namespace {
std::string scene_with_root(const std::string& root) { return R"({"version": 1, "root": )" + root + "}"; }
}  // namespace

TEST_CASE("malformed JSON reports line and column") {
  auto e = errors_of("{\n  \"version\": 1,\n  \"root\": {\"op\": \"sphere\" \"radius\": 1}\n}");
  REQUIRE(e.size() == 1);
  CHECK(e[0].location == "3:34");  // where the parser gave up: the end of the unexpected token
  CHECK(e[0].message.find("invalid JSON") != std::string::npos);
}

TEST_CASE("truncated JSON is a syntax error at the end") {
  auto e = errors_of("{\"version\": 1, \"root\": {");
  REQUIRE(e.size() == 1);
  CHECK(e[0].location.find("1:") == 0);
}

TEST_CASE("an empty file is rejected") {
  CHECK(has_error(errors_of(""), "", "the file is empty"));
  CHECK(has_error(errors_of("  \n\t "), "", "the file is empty"));
}

TEST_CASE("a scene that is not an object is rejected") {
  CHECK(has_error(errors_of("[1, 2]"), "", "the scene is an array"));
  CHECK(has_error(errors_of("42"), "", "the scene is a number"));
}

TEST_CASE("a missing or wrong version is rejected") {
  CHECK(has_error(errors_of(R"({"root": {"op": "sphere", "radius": 1}})"), "", "missing \"version\""));
  CHECK(has_error(errors_of(R"({"version": 2, "root": {"op": "sphere", "radius": 1}})"), "/version", "unsupported version 2"));
}

TEST_CASE("a missing root is rejected") {
  CHECK(has_error(errors_of(R"({"version": 1})"), "", "missing \"root\""));
}

TEST_CASE("wrong types name the field and the expected type") {
  auto e = errors_of(scene_with_root(R"({"op": "sphere", "radius": "big"})"));
  CHECK(has_error(e, "/root/radius", "radius is a string (a number)"));
  e = errors_of(scene_with_root(R"({"op": "box", "half_size": [1, 2]})"));
  CHECK(has_error(e, "/root/half_size", "has 2 components"));
  e = errors_of(scene_with_root(R"({"op": "union", "children": {"op": "sphere"}})"));
  CHECK(has_error(e, "/root/children", "children is an object (an array of nodes)"));
  e = errors_of(scene_with_root(R"({"op": "mirror", "axes": "xw", "child": {"op": "sphere", "radius": 1}})"));
  CHECK(has_error(e, "/root/axes", "not a set of axes"));
  e = errors_of(scene_with_root("true"));
  CHECK(has_error(e, "/root", "a child is a boolean"));
}

TEST_CASE("unknown ops suggest the closest kind") {
  auto e = errors_of(scene_with_root(R"({"op": "sphear", "radius": 1})"));
  CHECK(has_error(e, "/root/op", "unknown op \"sphear\"; did you mean \"sphere\"?"));
}

TEST_CASE("unknown fields suggest the closest field and list the allowed ones") {
  auto e = errors_of(scene_with_root(R"({"op": "sphere", "radius": 1, "raduis": 2})"));
  CHECK(has_error(e, "/root/raduis", "did you mean \"radius\"?"));
  CHECK(has_error(e, "/root/raduis", "allowed: op, description, radius"));
  e = errors_of(R"({"version": 1, "rot": {}, "root": {"op": "sphere", "radius": 1}})");
  CHECK(has_error(e, "/rot", "did you mean \"root\"?"));
}

TEST_CASE("unknown enum values suggest the closest choice") {
  auto e = errors_of(scene_with_root(
      R"({"op": "smooth_union", "k": 0.2, "kernel": "cubix", "children": [{"op": "sphere", "radius": 1}]})"));
  CHECK(has_error(e, "/root/kernel", "did you mean \"cubic\"?"));
}

TEST_CASE("missing fields name the field") {
  auto e = errors_of(scene_with_root(R"({"op": "torus", "major_radius": 1})"));
  CHECK(has_error(e, "/root", "torus needs \"minor_radius\""));
  e = errors_of(scene_with_root(R"({"radius": 1})"));
  CHECK(has_error(e, "/root", "node has no \"op\""));
}

TEST_CASE("references to missing nodes and params are reported with suggestions") {
  auto e = errors_of(R"({"version": 1, "nodes": {"ball": {"op": "sphere", "radius": 1}}, "root": "bal"})");
  CHECK(has_error(e, "/root", "no node named \"bal\"; did you mean \"ball\"?"));
  e = errors_of(R"({"version": 1, "params": {"size": {"type": "float", "default": 1, "min": 0, "max": 2}},
                   "root": {"op": "sphere", "radius": {"param": "sise"}}})");
  CHECK(has_error(e, "/root/radius/param", "no param named \"sise\"; did you mean \"size\"?"));
  e = errors_of(R"({"version": 1, "root": {"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": 1}}})");
  CHECK(has_error(e, "/root/positions", "no param named \"pts\""));
}

TEST_CASE("param references of the wrong type are rejected") {
  auto e = errors_of(R"({"version": 1, "params": {"c": {"type": "vec3", "default": [1, 1, 1]}},
                        "root": {"op": "sphere", "radius": {"param": "c"}}})");
  CHECK(has_error(e, "/root/radius", "param \"c\" is a vec3, radius needs a float"));
}

TEST_CASE("cycles through named nodes are named") {
  auto e = errors_of(R"({"version": 1, "nodes": {
      "a": {"op": "translate", "offset": [1, 0, 0], "child": "b"},
      "b": {"op": "union", "children": ["a", {"op": "sphere", "radius": 1}]}},
      "root": "a"})");
  REQUIRE(e.size() == 1);
  CHECK(e[0].message.find("cycle: a -> b -> a") != std::string::npos);
  auto self = errors_of(R"({"version": 1, "nodes": {"a": {"op": "round", "radius": 1, "child": "a"}}, "root": "a"})");
  CHECK(self[0].message.find("cycle: a -> a") != std::string::npos);
}

TEST_CASE("values out of range say what is allowed") {
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "sphere", "radius": -1})")), "/root/radius", "radius must be >= 0"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "scale", "factor": 0, "child": {"op": "sphere", "radius": 1}})")),
                  "/root/factor", "factor must be >= 0.000001 and <= 1000000"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "box", "half_size": [1, -2, 1]})")), "/root/half_size/1",
                  "half_size must be >= 0"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "ellipsoid", "radii": [1, 0, 1]})")), "/root/radii/1", "radii must be > 0"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "round_box", "half_size": [1, 0.2, 1], "radius": 0.5})")),
                  "/root/radius", "radius <= min(half_size)"));
  CHECK(has_error(errors_of(scene_with_root(
                      R"({"op": "repeat_finite", "period": 2, "count": [0, 1, 1], "child": {"op": "sphere", "radius": 1}})")),
                  "/root/count/0", "count must be >= 1"));
  CHECK(has_error(errors_of(scene_with_root(
                      R"({"op": "repeat_finite", "period": 2, "count": [1.5, 1, 1], "child": {"op": "sphere", "radius": 1}})")),
                  "/root/count/0", "not a whole number"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "plane", "normal": [0, 0, 0]})")), "/root/normal", "plane normal is zero"));
}

TEST_CASE("a param whose range reaches invalid values is rejected where it is used") {
  auto e = errors_of(R"({"version": 1, "params": {"r": {"type": "float", "default": 1, "min": -1, "max": 2}},
                        "root": {"op": "sphere", "radius": {"param": "r"}}})");
  CHECK(has_error(e, "/root/radius", "param \"r\" can take values outside the range of radius: its range [-1, 2]"));
  e = errors_of(R"({"version": 1, "params": {"r": {"type": "float", "default": 1}},
                   "root": {"op": "sphere", "radius": {"param": "r"}}})");
  CHECK(has_error(e, "/root/radius", "its range [-inf, inf]"));
}

TEST_CASE("bad params are reported") {
  auto e = errors_of(R"({"version": 1, "params": {"r": {"type": "float", "default": 5, "min": 0, "max": 2}},
                        "root": {"op": "sphere", "radius": 1}})");
  CHECK(has_error(e, "/params/r/default", "outside [0, 2]"));
  e = errors_of(R"({"version": 1, "params": {"r": {"type": "flaot", "default": 1}}, "root": {"op": "sphere", "radius": 1}})");
  CHECK(has_error(e, "/params/r/type", "did you mean \"float\"?"));
  e = errors_of(R"({"version": 1, "params": {"9r": {"type": "float", "default": 1}}, "root": {"op": "sphere", "radius": 1}})");
  CHECK(has_error(e, "/params/9r", "is not an identifier"));
  e = errors_of(R"({"version": 1, "params": {"n": {"type": "float", "default": 2}},
                   "root": {"op": "iterate", "count": {"param": "n"}, "base": {"op": "sphere", "radius": 1},
                            "body": {"op": "sphere", "radius": 1}}})");
  CHECK(has_error(e, "/root/count", "not a static whole number"));
}

TEST_CASE("numbers that are not finite floats are rejected") {
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "sphere", "radius": 1e39})")), "/root/radius", "is not a finite float"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "sphere", "radius": 1e-300})")), "/root/radius", "underflows a float"));
  // JSON has no NaN or Infinity literals: they are syntax errors.
  CHECK(errors_of(scene_with_root(R"({"op": "sphere", "radius": NaN})"))[0].message.find("invalid JSON") != std::string::npos);
}

TEST_CASE("nesting 100000 levels deep is rejected cleanly") {
  std::string deep;
  const int levels = 100000;
  for (int i = 0; i < levels; ++i) deep += R"({"op": "round", "radius": 0, "child": )";
  deep += R"({"op": "sphere", "radius": 1})";
  for (int i = 0; i < levels; ++i) deep += "}";
  auto e = errors_of(scene_with_root(deep));
  REQUIRE(e.size() == 1);
  CHECK(e[0].message.find("nests deeper than 512 levels") != std::string::npos);
  // Plain arrays nested deeply too.
  auto arrays = errors_of(std::string(100000, '[') + std::string(100000, ']'));
  CHECK(arrays[0].message.find("nests deeper") != std::string::npos);
}

TEST_CASE("a chain of named nodes deeper than the graph limit is rejected without recursion") {
  std::string nodes;
  const int chain = 5000;
  for (int i = 0; i < chain; ++i)
    nodes += "\"n" + std::to_string(i) + "\": {\"op\": \"round\", \"radius\": 0, \"child\": \"n" + std::to_string(i + 1) + "\"},";
  nodes += "\"n" + std::to_string(chain) + "\": {\"op\": \"sphere\", \"radius\": 1}";
  auto e = errors_of(R"({"version": 1, "nodes": {)" + nodes + R"(}, "root": "n0"})");
  CHECK(has_error(e, "/root", "nodes deep"));
}

TEST_CASE("a graph that shares nodes into more uses than the documented limit is rejected") {
  // Level i is a union of level i - 1 and a translated level i - 1: 2^levels paths to the sphere.
  auto doubling = [](int levels) {
    std::string nodes = R"("n0": {"op": "sphere", "radius": 0.5})";
    for (int i = 1; i <= levels; ++i)
      nodes += ",\"n" + std::to_string(i) + "\": {\"op\": \"union\", \"children\": [\"n" + std::to_string(i - 1) +
               "\", {\"op\": \"translate\", \"offset\": [1, 0, 0], \"child\": \"n" + std::to_string(i - 1) + "\"}]}";
    return R"({"version": 1, "nodes": {)" + nodes + R"(}, "root": "n)" + std::to_string(levels) + "\"}";
  };
  // Level i has 3 * 2^i - 2 uses (2 + twice level i - 1's): 196,606 at 16 levels, within the limit.
  CHECK(scene_from(doubling(16)).root >= 0);
  auto e = errors_of(doubling(17));  // 393,214 uses
  CHECK(has_error(e, "/root", "expands to 393214 node uses"));
  CHECK(has_error(e, "/root", "at most 200000 node uses"));
  // An iterate body counts once per copy: 64 copies of a union of 4,000 spheres.
  std::string spheres;
  for (int i = 0; i < 4000; ++i) spheres += std::string(i ? "," : "") + R"({"op": "sphere", "radius": 1})";
  auto it = errors_of(scene_with_root(R"({"op": "iterate", "count": 64, "base": {"op": "sphere", "radius": 1},
      "body": {"op": "union", "children": [)" + spheres + "]}}"));
  CHECK(has_error(it, "/root", "node uses"));
}

TEST_CASE("more nodes than the documented limit are rejected") {
  std::string children;
  for (std::size_t i = 0; i < kMaxSceneNodes + 5; ++i) children += std::string(i ? "," : "") + R"({"op":"sphere","radius":1})";
  auto e = errors_of(scene_with_root(R"({"op": "union", "children": [)" + children + "]}"));
  CHECK(e.back().message.find("more than 200000 nodes") != std::string::npos);
}

TEST_CASE("files that are not UTF-8 are rejected with a location") {
  std::string bad = "{\"version\": 1, \"root\": {\"op\": \"sph\xff\xfe\", \"radius\": 1}}";
  auto e = errors_of(bad);
  REQUIRE(e.size() == 1);
  CHECK(e[0].message.find("not valid UTF-8 (byte offset 34)") != std::string::npos);
  CHECK(e[0].location == "1:35");
  // An overlong encoding of '/' is not UTF-8 either.
  CHECK(errors_of("{\"a\xc0\xaf\": 1}")[0].message.find("not valid UTF-8") != std::string::npos);
}

TEST_CASE("duplicate keys are rejected instead of silently keeping the last") {
  auto e = errors_of(scene_with_root(R"({"op": "sphere", "radius": 1, "radius": 2})"));
  CHECK(has_error(e, "/root/radius", "duplicate key"));
  auto nested = errors_of(scene_with_root(R"({"op": "union", "children": [{"op": "sphere", "radius": 1},
                                                                         {"op": "box", "op": "box", "half_size": 1}]})"));
  CHECK(has_error(nested, "/root/children/1/op", "duplicate key"));
}

TEST_CASE("all errors in a file are reported up to the limit") {
  auto e = errors_of(scene_with_root(R"({"op": "union", "children": [
      {"op": "sphere", "radius": -1}, {"op": "box"}, {"op": "nope"}, {"op": "torus", "major_radius": "x", "minor_radius": 1}]})"));
  CHECK(e.size() == 4);
  CHECK(has_error(e, "/root/children/0/radius", "must be >= 0"));
  CHECK(has_error(e, "/root/children/1", "box needs \"half_size\""));
  CHECK(has_error(e, "/root/children/2/op", "unknown op"));
  CHECK(has_error(e, "/root/children/3/major_radius", "is a string"));
  std::string many;
  for (int i = 0; i < 200; ++i) many += std::string(i ? "," : "") + R"({"op":"sphere","radius":-1})";
  DiagnosticSink sink("many.json");
  Scene s;
  REQUIRE_FALSE(load_scene_text(scene_with_root(R"({"op": "union", "children": [)" + many + "]}"), sink, s));
  CHECK(sink.error_count() == DiagnosticSink::kMaxErrors);
  CHECK(sink.format_all().find("stopped after 50 errors") != std::string::npos);
}

TEST_CASE("rotate takes exactly one of its two forms") {
  const std::string child = R"("child": {"op": "sphere", "radius": 1})";
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "rotate", )" + child + "}")), "/root", "either \"axis\" and \"angle\", or \"euler\""));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "rotate", "axis": [0, 1, 0], )" + child + "}")), "/root",
                  "\"axis\" without \"angle\""));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "rotate", "axis": [0, 1, 0], "angle": 1, "euler": [0, 0, 0], )" + child + "}")),
                  "/root", "not both"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "rotate", "axis": [0, 0, 0], "angle": 1, )" + child + "}")),
                  "/root/axis", "rotation axis is zero"));
}

TEST_CASE("JSON pointer tokens are escaped") {
  auto e = errors_of(R"({"version": 1, "params": {"a/b": {"type": "float", "default": 1}}, "root": {"op": "sphere", "radius": 1}})");
  CHECK(has_error(e, "/params/a~1b", "is not an identifier"));
}

TEST_CASE("round_box radius is checked against every value its params can take") {
  auto e = errors_of(R"({"version": 1, "params": {"r": {"type": "float", "default": 0.1, "min": 0, "max": 1}},
                        "root": {"op": "round_box", "half_size": [0.5, 0.5, 0.5], "radius": {"param": "r"}}})");
  CHECK(has_error(e, "/root/radius", "radius (up to) 1 is larger than the smallest component of half_size, 0.5"));
  CHECK_NOTHROW(scene_from(R"({"version": 1, "params": {"r": {"type": "float", "default": 0.1, "min": 0, "max": 0.5}},
                              "root": {"op": "round_box", "half_size": [0.5, 0.5, 0.5], "radius": {"param": "r"}}})"));
}

TEST_CASE("a description that is not a string is rejected for the scene and nodes and params") {
  auto e = errors_of(R"({"version": 1, "description": 3, "params": {"r": {"type": "float", "default": 1, "min": 0, "max": 2,
      "description": [1]}},
      "root": {"op": "sphere", "radius": {"param": "r"}, "description": {"a": 1}}})");
  CHECK(has_error(e, "/description", "\"description\" is a number (a string)"));
  CHECK(has_error(e, "/params/r/description", "\"description\" is an array (a string)"));
  CHECK(has_error(e, "/root/description", "\"description\" is an object (a string)"));
  CHECK(e.size() == 3);
  Scene ok = scene_from(R"({"version": 1, "params": {"r": {"type": "float", "default": 1, "min": 0, "max": 2,
      "description": "size"}}, "root": {"op": "sphere", "radius": {"param": "r"}, "description": "ball"}})");
  CHECK(ok.params.size() == 1);
}

TEST_CASE("a physics block without balls or bodies is rejected") {
  const std::string root = R"("root": {"op": "sphere", "radius": 1})";
  CHECK(has_error(errors_of(R"({"version": 1, "physics": {}, )" + root + "}"), "/physics",
                  "the physics block has no balls and no bodies"));
  CHECK(has_error(errors_of(R"({"version": 1, "physics": {"gravity": [0, -9.8, 0], "bodies": []}, )" + root + "}"),
                  "/physics", "no balls and no bodies"));
}

TEST_CASE("the extreme float literals the spec names are accepted") {
  CHECK(scene_from(scene_with_root(R"({"op": "sphere", "radius": 1.17549435e-38})")).nodes.size() == 1);
  CHECK(scene_from(scene_with_root(R"({"op": "sphere", "radius": 3.4028235e38})")).nodes.size() == 1);
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "sphere", "radius": 1.1754942e-38})")), "/root/radius",
                  "radius 1.1754942e-38 underflows a float (0, or a magnitude of at least 1.17549435e-38)"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "sphere", "radius": 3.4028236e38})")), "/root/radius",
                  "radius 3.4028236e38 is not a finite float (magnitudes up to 3.4028235e38)"));
}

TEST_CASE("a number beyond a double is not a finite float rather than a parser message") {
  auto e = errors_of(scene_with_root(R"({"op": "sphere", "radius": 1e400})"));
  REQUIRE(e.size() == 1);
  CHECK(e[0].location == "/root/radius");
  CHECK(e[0].message == "number 1e400 is not a finite float");
  auto a = errors_of(scene_with_root(R"({"op": "box", "half_size": [1, -1e999, 1]})"));
  REQUIRE(a.size() == 1);
  CHECK(a[0].location == "/root/half_size/1");
}

TEST_CASE("a number below every double is an underflow and not a silent 0 (issue 11)") {
  // 1e-400 reads as 0 in double; its digits say it is not 0, so it is reported where it stands.
  auto e = errors_of(scene_with_root(R"({"op": "sphere", "radius": 1e-400})"));
  REQUIRE(e.size() == 1);
  CHECK(e[0].location == "/root/radius");
  CHECK(e[0].message == "number 1e-400 underflows a float (it is not 0, but below every double)");
  auto a = errors_of(scene_with_root(R"({"op": "translate", "offset": [0, -2.5e-999, 0], "child": {"op": "sphere", "radius": 1}})"));
  REQUIRE(a.size() == 1);
  CHECK(a[0].location == "/root/offset/1");
  CHECK(a[0].message.find("underflows a float") != std::string::npos);
  // Zeros spelled with exponents stay zeros.
  for (const char* zero : {"0e-400", "0.000e5", "-0.0", "0E-999"})
    CHECK(scene_from(scene_with_root(std::string(R"({"op": "sphere", "radius": )") + zero + "}")).nodes.size() == 1);
}

TEST_CASE("numbers in messages print in shortest round-trip form") {
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "sphere", "radius": 1e39})")), "/root/radius",
                  "radius 1e39 is not a finite float"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "scale", "factor": 2e6, "child": {"op": "sphere", "radius": 1}})")),
                  "/root/factor", "factor 2000000 is out of range (factor must be >= 0.000001 and <= 1000000)"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "repeat_finite", "period": 1, "count": 1.5e5,
      "child": {"op": "sphere", "radius": 1}})")), "/root/count",
                  "count 150000 is out of range (count must be >= 1 and <= 100000)"));
  CHECK(has_error(errors_of(R"({"version": 1, "params": {"r": {"type": "float", "default": 1000, "min": 0, "max": 10}},
      "root": {"op": "sphere", "radius": {"param": "r"}}})"), "/params/r/default", "default 1000 is outside [0, 10]"));
  CHECK(shortest_double(1000) == "1000");
  CHECK(shortest_double(1e6) == "1000000");
  CHECK(shortest_double(0.1) == "0.1");
  CHECK(shortest_double(-2.5) == "-2.5");
  CHECK(shortest_double(1e-7) == "0.0000001");
  CHECK(shortest_double(1.5e-8) == "1.5e-8");
  CHECK(shortest_double(1e21) == "1e21");
  CHECK(shortest_double(123456789012345680000.0) == "123456789012345680000");
  CHECK(shortest_double(0.0) == "0");
  for (double v : {1000.0, 1e6, 0.1, 1e-7, 1.5e-8, 1e21, 3.4028234663852886e38, 2.2250738585072014e-308, 1.7976931348623157e308, 12.5e-3})
    CHECK(std::stod(shortest_double(v)) == v);
}

TEST_CASE("a did-you-mean never suggests the name itself") {
  CHECK(did_you_mean("ball", {"ball", "balls"}) == "balls");
  CHECK(did_you_mean("ball", {"ball"}).empty());
  // A param that exists but is not a vec3_array: named as such, with no suggestion of itself.
  auto e = errors_of(R"({"version": 1, "params": {"pts": {"type": "vec3", "default": [0, 0, 0]}},
      "root": {"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": 1}}})");
  REQUIRE(!e.empty());
  for (const auto& d : e) CHECK(d.message.find("did you mean \"pts\"") == std::string::npos);
  // A body driving a static vec3 param: that param is not suggested as the fix for itself.
  e = errors_of(R"({"version": 1, "params": {"ball": {"type": "vec3", "default": [0, 0, 0], "static": true}},
      "physics": {"bodies": [{"drives": "ball"}]},
      "root": {"op": "translate", "offset": {"param": "ball"}, "child": {"op": "sphere", "radius": 1}}})");
  CHECK(has_error(e, "/physics/bodies/0/drives", "\"ball\" is not a vec3 param that can be driven"));
  for (const auto& d : e) CHECK(d.message.find("did you mean") == std::string::npos);
}

TEST_CASE("an invalid param is reported once and not again where it is used") {
  auto e = errors_of(R"({"version": 1, "params": {"r": {"type": "flaot", "default": 1}, "pts": {"default": []},
      "2bad": {"type": "float", "default": 1}},
      "physics": {"balls": {"positions": "pts"}},
      "root": {"op": "union", "children": [{"op": "sphere", "radius": {"param": "r"}},
        {"op": "sphere", "radius": {"param": "2bad"}},
        {"op": "instances", "positions": "pts", "child": {"op": "sphere", "radius": 1}}]}})");
  CHECK(has_error(e, "/params/r/type", "unknown param type \"flaot\""));
  CHECK(has_error(e, "/params/pts", "param needs a \"type\""));
  CHECK(has_error(e, "/params/2bad", "is not an identifier"));
  for (const auto& d : e) CHECK(d.message.find("no param named") == std::string::npos);
  CHECK(e.size() == 3);
  // A name that is defined nowhere is still reported.
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "sphere", "radius": {"param": "nothing"}})")), "/root/radius/param",
                  "no param named \"nothing\""));
}

// The whole document's JSON Pointer is "" (RFC 6901; "/" is the member named ""): a whole-file error
// prints the file alone (issue 26).
TEST_CASE("whole-file errors carry the document pointer") {
  for (const char* doc : {R"({"root": {"op": "sphere", "radius": 1}})", R"({"version": 1})", "[1]"}) {
    auto e = errors_of(doc);
    REQUIRE(!e.empty());
    CHECK(e[0].location == "");
    CHECK(e[0].format().rfind(e[0].file + ": error: ", 0) == 0);
  }
  auto deep = errors_of(std::string(1000, '[') + std::string(1000, ']'));
  REQUIRE(deep.size() == 1);
  CHECK(deep[0].location == "");
}

TEST_CASE("animate takes a float param with a range and a rate and a mode") {
  auto with = [](const std::string& param) {
    return errors_of(R"({"version": 1, "params": {"r": )" + param + R"(}, "root": {"op": "sphere", "radius": 1}})");
  };
  Scene ok = scene_from(R"({"version": 1, "params": {"r": {"type": "float", "default": 0.5, "min": 0, "max": 1, "animate": {"rate": 2, "mode": "bounce"}}},
                    "root": {"op": "sphere", "radius": {"param": "r"}}})");
  CHECK(ok.params.at(0).animate_rate == 2);
  CHECK(ok.params.at(0).animate_bounce);
  CHECK(has_error(with(R"({"type": "float", "default": 0.5, "min": 0, "animate": {"rate": 1}})"), "/params/r/animate", "finite min below its max"));
  CHECK(has_error(with(R"({"type": "vec3", "default": [0, 0, 0], "min": 0, "max": 1, "animate": {"rate": 1}})"), "/params/r/animate", "float param"));
  CHECK(has_error(with(R"({"type": "float", "default": 0.5, "min": 0, "max": 1, "static": true, "animate": {"rate": 1}})"), "/params/r/animate", "not static"));
  CHECK(has_error(with(R"({"type": "float", "default": 0.5, "min": 0, "max": 1, "animate": {"rate": 0}})"), "/params/r/animate/rate", "rate 0"));
  CHECK(has_error(with(R"({"type": "float", "default": 0.5, "min": 0, "max": 1, "animate": {"mode": "wrap"}})"), "/params/r/animate", "needs a \"rate\""));
  CHECK(has_error(with(R"({"type": "float", "default": 0.5, "min": 0, "max": 1, "animate": {"rate": 1, "mode": "loop"}})"), "/params/r/animate/mode", "\"bounce\""));
  CHECK(has_error(with(R"({"type": "float", "default": 0.5, "min": 0, "max": 1, "animate": {"rate": 1, "speed": 2}})"), "/params/r/animate/speed", ""));
  CHECK(has_error(with(R"({"type": "float", "default": 0.5, "min": 0, "max": 1, "animate": 3})"), "/params/r/animate", "an object"));
}

// Issue 26's messages, each as a new user met it.
TEST_CASE("version 1.0 is version 1 and a string version says it is a string") {
  CHECK(scene_from(R"({"version": 1.0, "root": {"op": "sphere", "radius": 1}})").root >= 0);
  CHECK(has_error(errors_of(R"({"version": "1", "root": {"op": "sphere", "radius": 1}})"), "/version", "\"version\" is a string"));
  CHECK(has_error(errors_of(R"({"version": 1.5, "root": {"op": "sphere", "radius": 1}})"), "/version", "unsupported version 1.5"));
}

TEST_CASE("a misspelt field that begins an allowed one is suggested as that one") {
  // "pos" is nearer "fov" by edits, but it is "position" cut short.
  CHECK(did_you_mean("pos", {"position", "target", "fov"}) == "position");
  CHECK(did_you_mean("targ", {"position", "target", "fov"}) == "target");
  CHECK(did_you_mean("fob", {"position", "target", "fov"}) == "fov");  // no prefix: the nearest by edits
  CHECK(has_error(errors_of(R"({"version": 1, "root": {"op": "sphere", "radius": 1}, "render": {"camera": {"pos": [0, 0, 5]}}})"),
                  "/render/camera/pos", "did you mean \"position\"?"));
}

TEST_CASE("an unknown op's children are checked and names from other tools get sdfc's") {
  auto e = errors_of(scene_with_root(R"({"op": "smoth_union", "children": [{"op": "sphere", "radius": 1}, {"op": "cube"}]})"));
  CHECK(has_error(e, "/root/op", "unknown op \"smoth_union\"; did you mean \"smooth_union\"?"));
  CHECK(has_error(e, "/root/children/1/op", "unknown op \"cube\"; did you mean \"box\"?"));
  auto child = errors_of(scene_with_root(R"({"op": "twisty", "child": {"op": "sphere", "radius": -1}})"));
  CHECK(has_error(child, "/root/child/radius", "out of range"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "cylinder"})")), "/root/op", "did you mean \"capped_cylinder\"?"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "colour", "child": {"op": "sphere", "radius": 1}})")), "/root/op",
                  "did you mean \"color\"?"));
  CHECK(has_error(errors_of(scene_with_root(R"({"op": "difference", "children": []})")), "/root/op", "did you mean \"subtraction\"?"));
}

TEST_CASE("a count takes a static whole param for all three components") {
  const std::string params = R"("params": {"n": {"type": "float", "default": 3, "static": true}, "m": {"type": "float", "default": 3,
      "min": 1, "max": 4}, "v": {"type": "vec3", "default": [2, 2, 2], "static": true}})";
  auto scene = [&](const std::string& count) {
    return R"({"version": 1, )" + params + R"(, "root": {"op": "repeat_finite", "period": 2, "count": )" + count +
           R"(, "child": {"op": "sphere", "radius": 0.5}}})";
  };
  Scene whole = scene_from(scene(R"({"param": "n"})"));
  Scene listed = scene_from(scene(R"([{"param": "n"}, {"param": "n"}, {"param": "n"}])"));
  // The same field either way: three copies per axis.
  CHECK(print_module(lower_scene(whole), false) == print_module(lower_scene(listed), false));
  CHECK(has_error(errors_of(scene(R"({"param": "m"})")), "/root/count", "not a static whole number"));
  CHECK(has_error(errors_of(scene(R"({"param": "v"})")), "/root/count", "takes whole numbers fixed at compile time"));
}

TEST_CASE("a twist or bend whose radius is smaller than its child's reach warns naming both") {
  auto warnings = [](const std::string& text) {
    DiagnosticSink sink("turn.json");
    Scene s;
    REQUIRE(load_scene_text(text, sink, s));
    std::vector<Diagnostic> w;
    // The turns' warnings: a turn at the root also carries its Lipschitz factor there, which its own
    // warning says (tests/local_factors_test.cpp).
    for (const auto& d : sink.all())
      if (d.severity == Severity::Warning && d.message.find("Lipschitz factor") == std::string::npos) w.push_back(d);
    return w;
  };
  // A box reaching sqrt(1 + 0.25) = 1.118 from the y axis in xz, twisted within 0.5.
  auto short_twist = warnings(scene_with_root(R"({"op": "twist", "rate": 45, "radius": 0.5, "child": {"op": "box", "half_size": [1, 2, 0.5]}})"));
  REQUIRE(short_twist.size() == 1);
  CHECK(short_twist[0].location == "/root");
  CHECK(short_twist[0].message.find("twist radius 0.5 is smaller than its child's reach from the y axis, 1.118") != std::string::npos);
  auto short_bend = warnings(scene_with_root(R"({"op": "bend", "rate": 45, "radius": 1, "child": {"op": "sphere", "radius": 2}})"));
  REQUIRE(short_bend.size() == 1);
  CHECK(short_bend[0].message.find("bend radius 1 is smaller than its child's reach from the z axis") != std::string::npos);
  // Radii that reach: no warning (a param's largest value counts).
  CHECK(warnings(scene_with_root(R"({"op": "twist", "rate": 45, "radius": 1.2, "child": {"op": "box", "half_size": [1, 2, 0.5]}})")).empty());
  CHECK(warnings(R"({"version": 1, "params": {"r": {"type": "float", "default": 0.5, "min": 0, "max": 3}},
      "root": {"op": "bend", "rate": 45, "radius": {"param": "r"}, "child": {"op": "sphere", "radius": 2}}})").empty());
}
