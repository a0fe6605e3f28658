// JSON → Scene: checks the document against the scene format and the catalogue, reporting every
// problem it finds (up to the sink's limit) with a JSON pointer and what is allowed. This file holds
// the entry point, the top-level keys, and the checks every part uses (a float, an identifier); the
// parts, one concern each, are validate_params, validate_nodes, validate_fields, validate_rules and
// validate_graph.cpp, with the Validator they share in validate_internal.h (issue 27: validate.cpp
// was 924 lines).
#include <cctype>
#include <cmath>

#include "scene/json_checks.h"
#include "scene/validate_internal.h"
#include "support/float_format.h"
#include "support/task.h"

namespace sdfc {

using nlohmann::json;

const char* param_type_name(ParamType t) {
  switch (t) {
    case ParamType::Float: return "float";
    case ParamType::Vec3: return "vec3";
    case ParamType::Vec3Array: return "vec3_array";
  }
  return "?";
}

const FieldValue& SceneNode::field(const std::string& field_name) const {
  for (std::size_t i = 0; i < kind->fields.size(); ++i)
    if (kind->fields[i].name == field_name) return fields[i];
  throw InternalError("node kind " + kind->op + " has no field " + field_name);
}

int Scene::find_param(const std::string& name) const {
  for (std::size_t i = 0; i < params.size(); ++i)
    if (params[i].name == name) return static_cast<int>(i);
  return -1;
}

double Param::value_at(double t) const {
  if (!animated() || default_value.empty()) return default_value.empty() ? 0.0 : default_value[0];
  const double span = max[0] - min[0], x = default_value[0] - min[0] + animate_rate * t;
  auto mod = [](double a, double b) { return a - b * std::floor(a / b); };  // GLSL's mod
  return animate_bounce ? min[0] + span - std::fabs(mod(x, 2.0 * span) - span) : min[0] + mod(x, span);
}

namespace validation {

std::string json_kind(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  if (!std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return s.find("__") == std::string::npos;  // GLSL reserves identifiers with "__"
}

}  // namespace

void Validator::run() {
  if (!doc_.is_object()) {
    sink_.error("", "the scene is " + json_kind(doc_), "a scene is a JSON object with \"version\" and \"root\"");
    return;
  }
  static const std::vector<std::string> top = {"version", "root", "nodes", "params", "render",
                                               "physics", "description", "$schema"};
  check_keys(doc_, "", top, "scene");
  if (!doc_.contains("version")) {
    sink_.error("", "missing \"version\"", "add \"version\": 1");
  } else if (const json& v = doc_["version"]; !v.is_number()) {
    sink_.error("/version", "\"version\" is " + json_kind(v), "the number 1 (this sdfc reads version 1)");
  } else if (v.get<double>() != 1) {
    // 1.0 is 1, as counts take 2.0 (JSON has one kind of number).
    sink_.error("/version", "unsupported version " + value_text(v), "this sdfc reads version 1");
  }
  if (doc_.contains("render")) read_render_settings(doc_["render"], sink_, scene_.render_settings);
  if (doc_.contains("render")) scene_.render = doc_["render"];
  if (doc_.contains("physics")) scene_.physics = doc_["physics"];
  if (doc_.contains("description") && !doc_["description"].is_string())
    sink_.error("/description", "\"description\" is " + json_kind(doc_["description"]), "a string");
  if (doc_.contains("params")) read_params(doc_["params"]);
  // After the params: "positions" names one of them.
  if (doc_.contains("physics"))
    read_physics_settings(doc_["physics"], scene_.params, sink_, scene_.physics_settings, invalid_params_);
  if (doc_.contains("nodes")) read_named_nodes(doc_["nodes"]);
  if (!doc_.contains("root")) {
    sink_.error("", "missing \"root\"", "\"root\" is the scene's top node: an inline node or a node name");
  } else {
    scene_.root = run_task(node_ref(doc_["root"], "/root"));
  }
  if (!sink_.has_errors()) check_graph();
}

void Validator::check_keys(const json& obj, const std::string& ptr, const std::vector<std::string>& allowed,
                           const std::string& what) {
  report_unknown_keys(sink_, obj, ptr, allowed, what);
}

// "params" and "nodes" (`key`) map names to definitions (`entries`).
bool Validator::is_name_map(const json& j, const std::string& key, const std::string& entries) {
  if (j.is_object()) return true;
  sink_.error("/" + key, in_quotes(key) + " is " + json_kind(j), "an object mapping names to " + entries);
  return false;
}

// A param's or node's name (`what` says which): reported where it is not an identifier.
bool Validator::check_name(const std::string& name, const std::string& ptr, const std::string& what) {
  if (is_identifier(name)) return true;
  sink_.error(ptr, what + " name " + in_quotes(name) + " is not an identifier",
              "a letter, then letters, digits and single underscores, at most 64 characters");
  return false;
}

// A JSON number that is a finite, normal-or-zero float.
bool Validator::number(const json& j, const std::string& ptr, double& out, const std::string& what) {
  if (!j.is_number()) {
    sink_.error(ptr, what + " is " + json_kind(j), "a number");
    return false;
  }
  out = j.get<double>();
  if (!is_finite_float(out)) {
    sink_.error(ptr, what + " " + shortest_double(out) + " is not a finite float", "magnitudes up to 3.4028235e38");
    return false;
  }
  if (underflows_float(out)) {
    sink_.error(ptr, what + " " + shortest_double(out) + " underflows a float",
                "0, or a magnitude of at least 1.17549435e-38");
    return false;
  }
  return true;
}

}  // namespace validation

bool validate_scene(const json& doc, DiagnosticSink& sink, Scene& out) {
  out.file = sink.file();
  try {
    validation::Validator(doc, sink, out).run();
  } catch (const InputRejected&) {
  }
  return !sink.has_errors();
}

}  // namespace sdfc
