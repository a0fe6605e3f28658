#pragma once
// The validator's class, shared by its parts (validate*.cpp, one concern each; validate.cpp says
// which) and private to them: the rest of the compiler calls validate_scene (scene.h). One object
// validates one document, in one pass, writing the scene as it goes.
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"
#include "support/diagnostics.h"
#include "support/task.h"

namespace sdfc::validation {

using json = nlohmann::json;

// How a message names a JSON value's type ("a string", "an array").
std::string json_kind(const json& j);
std::string in_quotes(const std::string& s);

class Validator {
 public:
  Validator(const json& doc, DiagnosticSink& sink, Scene& scene) : doc_(doc), sink_(sink), scene_(scene) {}

  void run();

 private:
  const json& doc_;
  DiagnosticSink& sink_;
  Scene& scene_;
  std::map<std::string, int> named_;
  std::set<std::string> invalid_params_;  // params whose definition had an error (already reported)

  // validate.cpp: what every part uses.
  void check_keys(const json& obj, const std::string& ptr, const std::vector<std::string>& allowed,
                  const std::string& what);
  bool number(const json& j, const std::string& ptr, double& out, const std::string& what);
  bool is_name_map(const json& j, const std::string& key, const std::string& entries);
  bool check_name(const std::string& name, const std::string& ptr, const std::string& what);

  // validate_params.cpp: the "params" object.
  bool bound_list(const json& j, const std::string& ptr, std::size_t n, std::vector<double>& out,
                  const std::string& what);
  void read_params(const json& j);
  bool read_animate(const json& a, const std::string& ptr, Param& p);

  // validate_nodes.cpp: named and inline nodes, their ops, keys and children.
  void read_named_nodes(const json& j);
  Task<int> node_ref(const json& j, std::string ptr);
  Task<int> parse_node(const json& j, std::string ptr, int slot);
  static void fill_default(const FieldSpec& spec, FieldValue& fv);
  Task<> read_children(const json& j, std::string ptr, const FieldSpec& spec, FieldValue& fv);

  // validate_fields.cpp: one field's value, and param references.
  int param_ref(const json& j, const std::string& ptr);
  bool param_in_range(const Param& p, int component, const Range& r, const std::string& ptr, const std::string& field);
  bool scalar(const json& j, const std::string& ptr, const FieldSpec& spec, Scalar& out, bool whole);
  void read_field(const json& j, const std::string& ptr, const FieldSpec& spec, FieldValue& fv);

  // validate_rules.cpp: rules between a node's fields.
  static bool literal_zero_vec(const FieldValue& f);
  std::pair<double, double> bounds(const Scalar& s) const;
  void check_node(const SceneNode& n);
  void check_instance_colours(const SceneNode& n, int, int colours);

  // validate_graph.cpp: cycles, depth and expansion of the whole graph.
  void check_graph();
  double copies(const SceneNode& n) const;
};

}  // namespace sdfc::validation
