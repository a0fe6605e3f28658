#pragma once
// The validated scene: what the JSON said, with every reference resolved and every value checked
// against the catalogue. Node indices are positions in Scene::nodes; children may be shared (a DAG).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "catalogue/catalogue.h"
#include "scene/physics_settings.h"
#include "scene/render_settings.h"
#include "support/diagnostics.h"

namespace sdfc {

enum class ParamType { Float, Vec3, Vec3Array };
const char* param_type_name(ParamType t);

struct Param {
  std::string name;
  std::string pointer;
  ParamType type = ParamType::Float;
  std::vector<double> default_value;  // 1, 3, or 3*count components
  std::vector<double> min, max;       // per component (1 or 3); +-inf when not given
  bool is_static = false;             // folded into the code as a constant
  std::size_t max_count = 0;          // Vec3Array: size of the uniform array
  // "animate": a float param driven by time, t seconds from the start (spec/scene-format.md):
  // "wrap" runs min -> max and starts again, "bounce" runs back and forth; rate 0: not animated.
  double animate_rate = 0;
  bool animate_bounce = false;
  std::size_t components() const { return type == ParamType::Float ? 1 : 3; }
  bool animated() const { return animate_rate != 0; }
  // The value at time t (the default at t = 0). One formula, written three times: here, in the
  // Shadertoy define (glsl/emit.cpp) and in the web page's script (web/web_export.cpp).
  double value_at(double t) const;
};

// One numeric component: a literal, or a component of a param (component -1: a float param).
struct Scalar {
  double literal = 0.0;
  int param = -1;
  int component = -1;
};

struct FieldValue {
  bool present = false;                // false: absent and optional (defaults already filled in)
  std::vector<Scalar> scalars;         // Float: 1, Vec3/CountVec3: 3, Count: 1
  int vec_param = -1;                  // Vec3 given as {"param": NAME} of a vec3 param
  std::vector<int> children;           // Node: 1, NodeList: n
  int choice = 0;                      // Enum: index into FieldSpec::choices
  std::uint32_t axes = 0;              // Axes: bit 0 = x, 1 = y, 2 = z
  int array_param = -1;                // ArrayParam
};

struct SceneNode {
  const NodeKind* kind = nullptr;
  std::string pointer;              // where the node's JSON object is
  std::string name;                 // set for named nodes
  std::vector<FieldValue> fields;   // parallel to kind->fields
  FieldValue color;                 // the "color" member of a node whose kind has no color field
  const FieldValue& field(const std::string& field_name) const;
};

struct Scene {
  std::string file;
  std::vector<Param> params;
  std::vector<SceneNode> nodes;
  int root = -1;
  nlohmann::json render;   // the render block as given
  RenderSettings render_settings;  // ... read and checked
  nlohmann::json physics;  // the physics block as given
  PhysicsSettings physics_settings;  // ... read and checked
  int find_param(const std::string& name) const;
};

// Reads a scene file's bytes into JSON: size, UTF-8, syntax, depth and duplicate keys are checked.
// Returns false (with diagnostics in the sink) when the file is not usable JSON.
bool read_scene_json(const std::string& bytes, DiagnosticSink& sink, nlohmann::json& out);
bool read_file_bytes(const std::string& path, std::string& out, DiagnosticSink& sink);

// Checks the JSON against the format and the catalogue. Returns false when any error was reported.
bool validate_scene(const nlohmann::json& doc, DiagnosticSink& sink, Scene& out);

}  // namespace sdfc
