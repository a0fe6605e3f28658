// JSON → Scene: checks the document against the scene format and the catalogue, reporting every
// problem it finds (up to the sink's limit) with a JSON pointer and what is allowed.
#include <cfloat>
#include <cmath>
#include <functional>
#include <set>

#include "scene/json_checks.h"
#include "scene/scene.h"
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

namespace {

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

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  if (!std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return s.find("__") == std::string::npos;  // GLSL reserves identifiers with "__"
}

// Names users bring from other SDF tools (Inigo Quilez's articles, Shadertoy, libfive, hg_sdf) for
// kinds sdfc spells otherwise: an unknown op that is one of them is answered with sdfc's name.
std::string op_synonym(const std::string& op) {
  static const std::pair<const char*, const char*> synonyms[] = {
      {"cube", "box"}, {"cuboid", "box"}, {"ball", "sphere"}, {"cylinder", "capped_cylinder"},
      {"cone", "capped_cone"}, {"colour", "color"}, {"difference", "subtraction"}, {"subtract", "subtraction"},
      {"intersect", "intersection"}, {"smooth_min", "smooth_union"}, {"smin", "smooth_union"},
      {"smooth_difference", "smooth_subtraction"}, {"blend", "smooth_union"}, {"move", "translate"},
      {"translation", "translate"}, {"rotation", "rotate"}, {"symmetry", "mirror"}, {"repetition", "repeat"},
      {"array", "instances"}, {"capped_torus_arc", "capped_torus"}, {"hexagonal_prism", "hex_prism"},
      {"triangular_prism", "tri_prism"}, {"octagonal_prism", "octagon_prism"}, {"chain_link", "link"}};
  for (const auto& [from, to] : synonyms)
    if (op == from && find_kind(to)) return to;
  return "";
}

class Validator {
 public:
  Validator(const json& doc, DiagnosticSink& sink, Scene& scene) : doc_(doc), sink_(sink), scene_(scene) {}

  void run() {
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

 private:
  const json& doc_;
  DiagnosticSink& sink_;
  Scene& scene_;
  std::map<std::string, int> named_;
  std::set<std::string> invalid_params_;  // params whose definition had an error (already reported)

  void check_keys(const json& obj, const std::string& ptr, const std::vector<std::string>& allowed,
                  const std::string& what) {
    report_unknown_keys(sink_, obj, ptr, allowed, what);
  }

  // A JSON number that is a finite, normal-or-zero float.
  bool number(const json& j, const std::string& ptr, double& out, const std::string& what) {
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

  bool bound_list(const json& j, const std::string& ptr, std::size_t n, std::vector<double>& out,
                  const std::string& what) {
    out.assign(n, 0.0);
    if (n == 3 && j.is_array()) {
      if (j.size() != 3) {
        sink_.error(ptr, what + " has " + std::to_string(j.size()) + " components", "3 numbers, or one for all");
        return false;
      }
      bool ok = true;
      for (std::size_t i = 0; i < 3; ++i) ok &= number(j[i], pointer_join(ptr, i), out[i], what);
      return ok;
    }
    double v;
    if (!number(j, ptr, v, what)) return false;
    out.assign(n, v);
    return true;
  }

  void read_params(const json& j) {
    if (!j.is_object()) {
      sink_.error("/params", "\"params\" is " + json_kind(j), "an object mapping names to params");
      return;
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::string ptr = pointer_join("/params", it.key());
      Param p;
      p.name = it.key();
      p.pointer = ptr;
      invalid_params_.insert(p.name);  // until it is pushed below: uses of it are not reported again
      if (!is_identifier(p.name)) {
        sink_.error(ptr, "param name " + in_quotes(p.name) + " is not an identifier",
                    "a letter, then letters, digits and single underscores, at most 64 characters");
        continue;
      }
      const json& d = it.value();
      if (!d.is_object()) {
        sink_.error(ptr, "param is " + json_kind(d), "an object with \"type\" and \"default\"");
        continue;
      }
      check_keys(d, ptr, {"type", "default", "min", "max", "static", "max_count", "description", "animate"}, "param");
      if (d.contains("description") && !d["description"].is_string())
        sink_.error(pointer_join(ptr, "description"), "\"description\" is " + json_kind(d["description"]), "a string");
      if (!d.contains("type") || !d["type"].is_string()) {
        sink_.error(ptr, "param needs a \"type\"", "\"float\", \"vec3\" or \"vec3_array\"");
        continue;
      }
      std::string type = d["type"].get<std::string>();
      if (type == "float") p.type = ParamType::Float;
      else if (type == "vec3") p.type = ParamType::Vec3;
      else if (type == "vec3_array") p.type = ParamType::Vec3Array;
      else {
        std::string hint = did_you_mean(type, {"float", "vec3", "vec3_array"});
        sink_.error(pointer_join(ptr, "type"),
                    "unknown param type " + in_quotes(type) + (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                    "\"float\", \"vec3\" or \"vec3_array\"");
        continue;
      }
      std::size_t n = p.components();
      bool ok = true;
      p.min.assign(n, -std::numeric_limits<double>::infinity());
      p.max.assign(n, std::numeric_limits<double>::infinity());
      if (d.contains("min")) ok &= bound_list(d["min"], pointer_join(ptr, "min"), n, p.min, "min");
      if (d.contains("max")) ok &= bound_list(d["max"], pointer_join(ptr, "max"), n, p.max, "max");
      if (d.contains("static")) {
        if (!d["static"].is_boolean()) {
          sink_.error(pointer_join(ptr, "static"), "\"static\" is " + json_kind(d["static"]), "true or false");
          ok = false;
        } else {
          p.is_static = d["static"].get<bool>();
        }
      }
      if (!d.contains("default")) {
        sink_.error(ptr, "param needs a \"default\"", type == "vec3_array" ? "an array of [x, y, z]" : "a value of its type");
        continue;
      }
      const json& def = d["default"];
      std::string dptr = pointer_join(ptr, "default");
      if (p.type == ParamType::Vec3Array) {
        if (!def.is_array()) {
          sink_.error(dptr, "default is " + json_kind(def), "an array of [x, y, z] positions");
          continue;
        }
        if (def.size() > kMaxArrayLength) {
          sink_.error(dptr, "default has " + std::to_string(def.size()) + " positions",
                      "at most " + std::to_string(kMaxArrayLength));
          continue;
        }
        for (std::size_t i = 0; i < def.size(); ++i) {
          std::string eptr = pointer_join(dptr, i);
          if (!def[i].is_array() || def[i].size() != 3) {
            sink_.error(eptr, "position is " + json_kind(def[i]) + (def[i].is_array() ? " of " + std::to_string(def[i].size()) : ""),
                        "an array of 3 numbers");
            ok = false;
            continue;
          }
          for (std::size_t c = 0; c < 3; ++c) {
            double v;
            ok &= number(def[i][c], pointer_join(eptr, c), v, "component");
            p.default_value.push_back(v);
          }
        }
        p.max_count = def.size();
        if (d.contains("max_count")) {
          const json& mc = d["max_count"];
          if (!mc.is_number_integer() || mc.get<long long>() < static_cast<long long>(def.size()) ||
              mc.get<long long>() > static_cast<long long>(kMaxArrayLength) || mc.get<long long>() < 1) {
            sink_.error(pointer_join(ptr, "max_count"), "max_count " + value_text(mc) + " is out of range",
                        "a whole number from max(1, the default's length) to " + std::to_string(kMaxArrayLength));
            ok = false;
          } else {
            p.max_count = static_cast<std::size_t>(mc.get<long long>());
          }
        }
        if (p.max_count == 0) {
          sink_.error(ptr, "a vec3_array param with an empty default needs a max_count", "max_count >= 1");
          ok = false;
        }
      } else {
        if (d.contains("max_count"))
          sink_.error(pointer_join(ptr, "max_count"), "max_count applies only to vec3_array params", "remove it");
        if (p.type == ParamType::Vec3 && !(def.is_array() && def.size() == 3)) {
          sink_.error(dptr, "default is " + json_kind(def), "an array of 3 numbers");
          continue;
        }
        if (!bound_list(def, dptr, n, p.default_value, "default")) continue;
      }
      if (!ok) continue;
      for (std::size_t c = 0; c < n; ++c) {
        if (p.min[c] > p.max[c]) {
          sink_.error(ptr, "min " + shortest_double(p.min[c]) + " is above max " + shortest_double(p.max[c]), "min <= max");
          ok = false;
          break;
        }
      }
      for (std::size_t i = 0; ok && i < p.default_value.size(); ++i) {
        double v = p.default_value[i];
        std::size_t c = i % n;
        if (v < p.min[c] || v > p.max[c]) {
          sink_.error(dptr, "default " + shortest_double(v) + " is outside [" + shortest_double(p.min[c]) + ", " +
                                shortest_double(p.max[c]) + "]",
                      "min <= default <= max");
          ok = false;
        }
      }
      if (ok && d.contains("animate")) ok = read_animate(d["animate"], pointer_join(ptr, "animate"), p);
      invalid_params_.erase(p.name);
      if (ok) scene_.params.push_back(std::move(p));
      else scene_.params.push_back(Param{p.name, ptr, p.type, std::vector<double>(n, 0.0), p.min, p.max, p.is_static, 1});
    }
  }

  // "animate": {"rate": R, "mode": "wrap" | "bounce"} on a float param with a finite range, not
  // static: its value follows time (Param::value_at), always inside [min, max].
  bool read_animate(const json& a, const std::string& ptr, Param& p) {
    const char* allowed = "an object {\"rate\": units per second, \"mode\": \"wrap\" or \"bounce\"}";
    if (!a.is_object()) {
      sink_.error(ptr, "animate is " + json_kind(a), allowed);
      return false;
    }
    check_keys(a, ptr, {"rate", "mode"}, "animate");
    if (p.type != ParamType::Float || p.is_static || !std::isfinite(p.min[0]) || !std::isfinite(p.max[0]) || !(p.min[0] < p.max[0])) {
      sink_.error(ptr, "only a float param that is not static and has a finite min below its max can be animated",
                  "\"type\": \"float\" with \"min\" and \"max\" (the values it runs through)");
      return false;
    }
    double rate = 0;
    if (!a.contains("rate") || !number(a["rate"], pointer_join(ptr, "rate"), rate, "rate")) {
      if (!a.contains("rate")) sink_.error(ptr, "animate needs a \"rate\"", "units per second, not 0");
      return false;
    }
    if (rate == 0) {
      sink_.error(pointer_join(ptr, "rate"), "rate 0 animates nothing", "units per second, not 0 (remove animate instead)");
      return false;
    }
    // Shadertoy's code runs the cycle in float from the cycles per second (glsl/emit.cpp): a rate
    // that many times the range is past float (a range of 1e-38 at rate 1e3), and past any display.
    if (!(std::fabs(rate) / (p.max[0] - p.min[0]) <= 1e30)) {
      sink_.error(pointer_join(ptr, "rate"),
                  "rate " + value_text(a["rate"]) + " runs through the range [min, max] more than 1e30 times a second",
                  "a rate of at most 1e30 x (max - min) units per second");
      return false;
    }
    if (a.contains("mode")) {
      const json& m = a["mode"];
      if (!m.is_string() || (m.get<std::string>() != "wrap" && m.get<std::string>() != "bounce")) {
        sink_.error(pointer_join(ptr, "mode"), "mode " + value_text(m) + " is not allowed", "\"wrap\" (the default) or \"bounce\"");
        return false;
      }
      p.animate_bounce = m.get<std::string>() == "bounce";
    }
    p.animate_rate = rate;
    return true;
  }

  void read_named_nodes(const json& j) {
    if (!j.is_object()) {
      sink_.error("/nodes", "\"nodes\" is " + json_kind(j), "an object mapping names to nodes");
      return;
    }
    // Reserve every name first, so nodes may refer to ones defined later in the file.
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::string ptr = pointer_join("/nodes", it.key());
      if (!is_identifier(it.key())) {
        sink_.error(ptr, "node name " + in_quotes(it.key()) + " is not an identifier",
                    "a letter, then letters, digits and single underscores, at most 64 characters");
        continue;
      }
      named_[it.key()] = static_cast<int>(scene_.nodes.size());
      SceneNode placeholder;
      placeholder.name = it.key();
      placeholder.pointer = ptr;
      scene_.nodes.push_back(std::move(placeholder));
    }
    for (auto it = j.begin(); it != j.end(); ++it) {
      auto slot = named_.find(it.key());
      if (slot == named_.end()) continue;
      if (!it.value().is_object()) {
        sink_.error(pointer_join("/nodes", it.key()), "named node is " + json_kind(it.value()),
                    "a node object with an \"op\"");
        continue;
      }
      run_task(parse_node(it.value(), pointer_join("/nodes", it.key()), slot->second));
    }
  }

  // Inline nodes nest as deep as the JSON does (512 levels): node_ref, parse_node and read_children
  // are coroutines (support/task.h), so that nesting costs heap rather than the native stack.
  // A child: an inline node object, or the name of a named node.
  Task<int> node_ref(const json& j, std::string ptr) {
    if (j.is_string()) {
      std::string name = j.get<std::string>();
      auto it = named_.find(name);
      if (it != named_.end()) co_return it->second;
      std::vector<std::string> names;
      for (const auto& [n, _] : named_) names.push_back(n);
      std::string hint = did_you_mean(name, names);
      sink_.error(ptr, "no node named " + in_quotes(name) + (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                  names.empty() ? "define it under \"nodes\"" : "a name defined under \"nodes\", or an inline node");
      co_return -1;
    }
    if (j.is_object()) co_return co_await parse_node(j, ptr, -1);
    sink_.error(ptr, "a child is " + json_kind(j), "an inline node object or the name of a named node");
    co_return -1;
  }

  Task<int> parse_node(const json& j, std::string ptr, int slot) {
    if (scene_.nodes.size() >= kMaxSceneNodes && slot < 0) {
      sink_.error(ptr, "the scene has more than " + std::to_string(kMaxSceneNodes) + " nodes",
                  "at most " + std::to_string(kMaxSceneNodes) + " nodes; use repeat, instances or iterate");
      throw InputRejected{};
    }
    if (sink_.full()) {
      sink_.error(ptr, "too many errors");  // dropped, but marks the report as cut short
      throw InputRejected{};
    }
    SceneNode node;
    node.pointer = ptr;
    if (slot >= 0) node.name = scene_.nodes[slot].name;
    int index = slot;
    if (index < 0) {
      index = static_cast<int>(scene_.nodes.size());
      scene_.nodes.emplace_back();
    }
    if (!j.contains("op")) {
      sink_.error(ptr, "node has no \"op\"", "\"op\" names the node kind, e.g. \"sphere\"");
      scene_.nodes[index] = std::move(node);
      co_return index;
    }
    if (!j["op"].is_string()) {
      sink_.error(pointer_join(ptr, "op"), "\"op\" is " + json_kind(j["op"]), "a string naming a node kind");
      scene_.nodes[index] = std::move(node);
      co_return index;
    }
    std::string op = j["op"].get<std::string>();
    const NodeKind* kind = find_kind(op);
    if (!kind) {
      std::string hint = op_synonym(op);
      if (hint.empty()) hint = did_you_mean(op, kind_names());
      sink_.error(pointer_join(ptr, "op"),
                  "unknown op " + in_quotes(op) + (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                  "see spec/nodes.md for the node kinds");
      scene_.nodes[index] = std::move(node);
      // Its children are still read, so that one pass reports their errors too (a misspelt union
      // over a misspelt primitive); the node itself stays invalid.
      for (const char* field : {"child", "children"}) {
        if (!j.contains(field)) continue;
        const json& c = j[field];
        if (c.is_array())
          for (std::size_t i = 0; i < c.size(); ++i) co_await node_ref(c[i], pointer_join(pointer_join(ptr, field), i));
        else if (c.is_object() || c.is_string())
          co_await node_ref(c, pointer_join(ptr, field));
      }
      co_return index;
    }
    node.kind = kind;
    std::vector<std::string> allowed = {"op", "description"};
    for (const auto& f : kind->fields) allowed.push_back(f.name);
    // Any node may carry a colour: the "color" member is a color node around it (spec/nodes.md).
    const bool own_color = kind->field("color") != nullptr;
    if (!own_color) allowed.push_back("color");
    check_keys(j, ptr, allowed, kind->op);
    if (j.contains("description") && !j["description"].is_string())
      sink_.error(pointer_join(ptr, "description"), "\"description\" is " + json_kind(j["description"]), "a string");
    if (!own_color && j.contains("color")) {
      node.color.present = true;
      read_field(j["color"], pointer_join(ptr, "color"), *kind_info(KindId::Color).field("color"), node.color);
    }
    node.fields.resize(kind->fields.size());
    for (std::size_t i = 0; i < kind->fields.size(); ++i) {
      const FieldSpec& spec = kind->fields[i];
      FieldValue& fv = node.fields[i];
      std::string fptr = pointer_join(ptr, spec.name);
      if (!j.contains(spec.name)) {
        if (spec.required) {
          sink_.error(ptr, kind->op + " needs " + in_quotes(spec.name), spec.doc);
        } else {
          fill_default(spec, fv);
        }
        continue;
      }
      fv.present = true;
      if (spec.type == FieldType::Node || spec.type == FieldType::NodeList) co_await read_children(j[spec.name], fptr, spec, fv);
      else read_field(j[spec.name], fptr, spec, fv);
    }
    check_node(node);
    scene_.nodes[index] = std::move(node);
    co_return index;
  }

  static void fill_default(const FieldSpec& spec, FieldValue& fv) {
    for (double v : spec.default_value) fv.scalars.push_back({v, -1, -1});
    if (spec.type == FieldType::Enum)
      fv.choice = static_cast<int>(std::find(spec.choices.begin(), spec.choices.end(), spec.default_choice) - spec.choices.begin());
  }

  // {"param": NAME} → the param's index, or -1 after reporting.
  int param_ref(const json& j, const std::string& ptr) {
    check_keys(j, ptr, {"param"}, "param reference");
    if (!j.contains("param") || !j["param"].is_string()) {
      sink_.error(ptr, "a param reference needs \"param\": NAME", "a number, or {\"param\": NAME}");
      return -1;
    }
    std::string name = j["param"].get<std::string>();
    int idx = scene_.find_param(name);
    if (idx < 0 && !invalid_params_.count(name)) {
      std::vector<std::string> names;
      for (const auto& p : scene_.params) names.push_back(p.name);
      std::string hint = did_you_mean(name, names);
      sink_.error(pointer_join(ptr, "param"),
                  "no param named " + in_quotes(name) + (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                  "a param defined under \"params\"");
    }
    return idx;
  }

  // Checks that every value a param can take is valid for the field it feeds.
  bool param_in_range(const Param& p, int component, const Range& r, const std::string& ptr, const std::string& field) {
    std::size_t c0 = component < 0 ? 0 : static_cast<std::size_t>(component);
    std::size_t c1 = component < 0 ? p.components() : c0 + 1;
    for (std::size_t c = c0; c < c1; ++c) {
      double lo = p.is_static ? p.default_value[c] : p.min[c];
      double hi = p.is_static ? p.default_value[c] : p.max[c];
      if (!r.contains_all(lo, hi)) {
        std::string span = p.is_static ? "its default " + shortest_double(lo)
                                        : "its range [" + shortest_double(lo) + ", " + shortest_double(hi) + "]";
        sink_.error(ptr, "param " + in_quotes(p.name) + " can take values outside the range of " + field + ": " + span,
                    field + " " + r.describe() + "; narrow the param's min and max");
        return false;
      }
    }
    return true;
  }

  bool scalar(const json& j, const std::string& ptr, const FieldSpec& spec, Scalar& out, bool whole) {
    bool integer = spec.type == FieldType::Count || spec.type == FieldType::CountVec3;
    if (j.is_object()) {
      int idx = param_ref(j, ptr);
      if (idx < 0) return false;
      const Param& p = scene_.params[idx];
      if (p.type != ParamType::Float) {
        sink_.error(ptr, "param " + in_quotes(p.name) + " is a " + param_type_name(p.type) + ", " + spec.name +
                             (whole ? " needs a float" : " components are floats"),
                     "a float param");
        return false;
      }
      if (integer) {
        if (!p.is_static || p.default_value[0] != std::floor(p.default_value[0])) {
          sink_.error(ptr, spec.name + " is fixed at compile time; param " + in_quotes(p.name) + " is not a static whole number",
                      "a whole number, or a static float param whose default is whole");
          return false;
        }
      }
      if (!param_in_range(p, -1, spec.range, ptr, spec.name)) return false;
      out = {0.0, idx, -1};
      return true;
    }
    double v;
    if (!number(j, ptr, v, spec.name)) return false;
    if (integer && v != std::floor(v)) {
      sink_.error(ptr, spec.name + " " + value_text(j) + " is not a whole number", "a whole number");
      return false;
    }
    if (!spec.range.contains(v)) {
      sink_.error(ptr, spec.name + " " + shortest_double(v) + " is out of range", spec.name + " " + spec.range.describe());
      return false;
    }
    out = {v, -1, -1};
    return true;
  }

  // A node or node list field: its children.
  Task<> read_children(const json& j, std::string ptr, const FieldSpec& spec, FieldValue& fv) {
    if (spec.type == FieldType::Node) {
      int c = co_await node_ref(j, ptr);
      if (c >= 0) fv.children = {c};
      co_return;
    }
    if (!j.is_array()) {
      sink_.error(ptr, spec.name + " is " + json_kind(j), "an array of nodes");
      co_return;
    }
    if (j.size() < spec.min_children) {
      sink_.error(ptr, spec.name + " has " + std::to_string(j.size()) + " entries",
                  "at least " + std::to_string(spec.min_children));
      co_return;
    }
    for (std::size_t i = 0; i < j.size(); ++i) {
      int c = co_await node_ref(j[i], pointer_join(ptr, i));
      if (c >= 0) fv.children.push_back(c);
    }
  }

  // Any other field.
  void read_field(const json& j, const std::string& ptr, const FieldSpec& spec, FieldValue& fv) {
    switch (spec.type) {
      case FieldType::Float:
      case FieldType::Count: {
        Scalar s;
        if (scalar(j, ptr, spec, s, true)) fv.scalars = {s};
        return;
      }
      case FieldType::Vec3:
      case FieldType::CountVec3: {
        if (j.is_array()) {
          if (j.size() != 3) {
            sink_.error(ptr, spec.name + " has " + std::to_string(j.size()) + " components", "3 components, or one number for all three");
            return;
          }
          std::vector<Scalar> s(3);
          bool ok = true;
          for (std::size_t i = 0; i < 3; ++i) ok &= scalar(j[i], pointer_join(ptr, i), spec, s[i], false);
          if (ok) fv.scalars = s;
          return;
        }
        if (!j.is_number() && !j.is_object()) {
          sink_.error(ptr, spec.name + " is " + json_kind(j),
                      spec.type == FieldType::Vec3 ? "[x, y, z], one number for all three, or {\"param\": NAME}"
                                                   : "[x, y, z] of whole numbers or static whole float params, or one for all three");
          return;
        }
        if (j.is_object()) {
          int idx = param_ref(j, ptr);
          if (idx < 0) return;
          const Param& p = scene_.params[idx];
          if (p.type == ParamType::Float) {
            // A float param for a vec3 field applies to all three components.
            Scalar s;
            if (scalar(j, ptr, spec, s, true)) fv.scalars = {s, s, s};
            return;
          }
          if (spec.type == FieldType::CountVec3) {
            // Counts are fixed at compile time, component by component (scalar() checks each).
            sink_.error(ptr, "param " + in_quotes(p.name) + " is a " + param_type_name(p.type) + "; " + spec.name +
                                 " takes whole numbers fixed at compile time",
                        "a static float param with a whole default (for all three), or [x, y, z] of them or of numbers");
            return;
          }
          if (p.type != ParamType::Vec3) {
            sink_.error(ptr, "param " + in_quotes(p.name) + " is a " + param_type_name(p.type) + ", " + spec.name + " needs a vec3",
                        "a vec3 or float param");
            return;
          }
          if (!param_in_range(p, -1, spec.range, ptr, spec.name)) return;
          fv.vec_param = idx;
          for (int c = 0; c < 3; ++c) fv.scalars.push_back({0.0, idx, c});
          return;
        }
        // One number (or float param) for all three components.
        Scalar s;
        if (scalar(j, ptr, spec, s, true)) fv.scalars = {s, s, s};
        return;
      }
      case FieldType::Axes: {
        if (!j.is_string()) {
          sink_.error(ptr, "axes is " + json_kind(j), "a string such as \"x\" or \"xz\"");
          return;
        }
        std::string a = j.get<std::string>();
        std::uint32_t mask = 0;
        bool ok = !a.empty();
        for (char c : a) {
          int bit = c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
          if (bit < 0 || (mask & (1u << bit))) ok = false;
          else mask |= 1u << bit;
        }
        if (!ok) {
          sink_.error(ptr, "axes " + in_quotes(a) + " is not a set of axes", "a non-empty subset of \"xyz\", each letter once");
          return;
        }
        fv.axes = mask;
        return;
      }
      case FieldType::Enum: {
        std::string list;
        for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
        if (!j.is_string()) {
          sink_.error(ptr, spec.name + " is " + json_kind(j), "one of " + list);
          return;
        }
        std::string v = j.get<std::string>();
        auto it = std::find(spec.choices.begin(), spec.choices.end(), v);
        if (it == spec.choices.end()) {
          std::string hint = did_you_mean(v, spec.choices);
          sink_.error(ptr, "unknown " + spec.name + " " + in_quotes(v) + (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                      "one of " + list);
          return;
        }
        fv.choice = static_cast<int>(it - spec.choices.begin());
        return;
      }
      case FieldType::Node:
      case FieldType::NodeList: throw InternalError("read_field of a node field (read_children reads them)");
      case FieldType::ArrayParam: {
        if (!j.is_string()) {
          sink_.error(ptr, spec.name + " is " + json_kind(j), "the name of a vec3_array param");
          return;
        }
        int idx = scene_.find_param(j.get<std::string>());
        if (idx < 0 && invalid_params_.count(j.get<std::string>())) return;  // its own error says why
        if (idx < 0 || scene_.params[idx].type != ParamType::Vec3Array) {
          std::vector<std::string> names;
          for (const auto& p : scene_.params)
            if (p.type == ParamType::Vec3Array) names.push_back(p.name);
          std::string hint = did_you_mean(j.get<std::string>(), names);
          sink_.error(ptr, (idx < 0 ? "no param named " : "param is not a vec3_array: ") + in_quotes(j.get<std::string>()) +
                               (hint.empty() ? "" : "; did you mean " + in_quotes(hint) + "?"),
                      "the name of a vec3_array param");
          return;
        }
        fv.array_param = idx;
        return;
      }
    }
  }

  static bool literal_zero_vec(const FieldValue& f) {
    if (f.scalars.size() != 3) return false;
    for (const auto& s : f.scalars)
      if (s.param >= 0 || s.literal != 0.0) return false;
    return true;
  }

  // The smallest and largest value a scalar can take: a literal, a static param's default, or a
  // uniform param's [min, max] (component-wise for components of a vec3 param).
  std::pair<double, double> bounds(const Scalar& s) const {
    if (s.param < 0) return {s.literal, s.literal};
    const Param& p = scene_.params[static_cast<std::size_t>(s.param)];
    std::size_t c = s.component < 0 ? 0 : static_cast<std::size_t>(s.component);
    if (p.is_static) return {p.default_value[c], p.default_value[c]};
    return {p.min[c], p.max[c]};
  }

  // Rules that involve more than one field of a node.
  void check_node(const SceneNode& n) {
    auto idx = [&](const std::string& name) {
      return static_cast<std::size_t>(n.kind->field(name) - n.kind->fields.data());
    };
    // The kind's forms (catalogue.h): exactly one set of fields, whole.
    if (!n.kind->forms.empty()) {
      auto quoted_and = [](const std::vector<std::string>& form) {
        std::string out;
        for (std::size_t i = 0; i < form.size(); ++i) out += (i ? " and " : "") + in_quotes(form[i]);
        return out;
      };
      std::size_t touched = 0;
      const std::vector<std::string>* partial = nullptr;
      for (const auto& form : n.kind->forms) {
        std::size_t given = 0;
        for (const auto& f : form) given += n.fields[idx(f)].present ? 1 : 0;
        if (given) ++touched;
        if (given && given < form.size()) partial = &form;
      }
      if (touched != 1) {
        std::string all;
        for (std::size_t i = 0; i < n.kind->forms.size(); ++i) all += (i ? ", or " : "") + quoted_and(n.kind->forms[i]);
        sink_.error(n.pointer, n.kind->op + " needs either " + all,
                    n.kind->forms.size() == 2 ? "one of the two forms, not both"
                                              : "exactly one of the " + std::to_string(n.kind->forms.size()) + " forms");
        return;
      }
      if (partial) {
        std::string has, lacks;  // the first given and the first missing field of the form
        for (const auto& f : *partial) {
          std::string& slot = n.fields[idx(f)].present ? has : lacks;
          if (slot.empty()) slot = f;
        }
        sink_.error(n.pointer, n.kind->op + " has " + in_quotes(has) + " without " + in_quotes(lacks), "give " + quoted_and(*partial));
        return;
      }
    }
    // The kind's limits between fields (catalogue.h, FieldLimit), for every value the params involved
    // can take.
    for (const FieldLimit& l : n.kind->limits) {
      const auto& lhs = n.fields[idx(l.field)].scalars;
      if (lhs.size() != 1) continue;  // the field's own error was reported
      auto [lo, hi] = bounds(lhs[0]);
      double largest = l.magnitude ? std::max(std::fabs(lo), std::fabs(hi)) : hi;
      double smallest = INFINITY;
      std::string which;
      for (const auto& name : l.limits)
        for (const auto& s : n.fields[idx(name)].scalars)
          if (bounds(s).first < smallest) smallest = bounds(s).first, which = name;
      if (!(largest > smallest)) continue;
      sink_.error(pointer_join(n.pointer, l.field),
                  (l.magnitude ? "|" + l.field + "| " : l.field + " ") + (lhs[0].param < 0 ? "" : "(up to) ") +
                      shortest_double(largest) + " is larger than " +
                      (n.fields[idx(which)].scalars.size() == 3 ? "the smallest component of " : "") + which + ", " +
                      shortest_double(smallest),
                  n.kind->limit_text(l) + ", for every value of the params involved");
    }
    switch (n.kind->id) {
      case KindId::Rotate: {
        bool axis = n.fields[idx("axis")].present;
        if (axis && literal_zero_vec(n.fields[idx("axis")]))
          sink_.error(pointer_join(n.pointer, "axis"), "rotation axis is zero", "a non-zero vector");
        break;
      }
      case KindId::Instances: {
        const FieldValue& colors = n.fields[idx("colors")];
        const int positions = n.fields[idx("positions")].array_param;
        if (colors.array_param >= 0 && positions >= 0) check_instance_colours(n, positions, colors.array_param);
        break;
      }
      case KindId::Plane:
        if (literal_zero_vec(n.fields[idx("normal")]))
          sink_.error(pointer_join(n.pointer, "normal"), "plane normal is zero", "a non-zero vector");
        break;
      case KindId::Iterate: {
        const auto& count = n.fields[idx("count")].scalars;
        const auto& scale = n.fields[idx("scale")].scalars;
        if (count.size() == 1 && scale.size() == 1 && scale[0].param < 0) {
          double c = count[0].param < 0 ? count[0].literal : scene_.params[static_cast<std::size_t>(count[0].param)].default_value[0];
          double smallest_or_largest = c > 1 ? std::pow(scale[0].literal, c - 1) : 1.0;
          if (smallest_or_largest < 1e-6 || smallest_or_largest > 1e6)
            sink_.error(pointer_join(n.pointer, "scale"),
                        "scale " + shortest_double(scale[0].literal) + " to the power count - 1 is " + shortest_double(smallest_or_largest),
                        "scale^(count-1) within [1e-6, 1e6], like a scale factor");
        }
        break;
      }
      default: break;
    }
  }

  // An instances node's colours (copy i takes colour i mod their count): at least one, each
  // component in [0, 1] for every value the param can take.
  void check_instance_colours(const SceneNode& n, int, int colours) {
    const Param& col = scene_.params[static_cast<std::size_t>(colours)];
    const std::string ptr = pointer_join(n.pointer, "colors");
    if (col.is_static && col.default_value.empty()) {
      sink_.error(ptr, "colors " + in_quotes(col.name) + " holds no colour", "at least one colour: copy i takes colour i mod their count");
      return;
    }
    for (std::size_t c = 0; c < 3; ++c) {
      double lo = col.min[c], hi = col.max[c];
      if (col.is_static) {  // the values themselves
        if (col.default_value.empty()) continue;
        lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = c; i < col.default_value.size(); i += 3)
          lo = std::min(lo, col.default_value[i]), hi = std::max(hi, col.default_value[i]);
      }
      if (!(lo >= 0 && hi <= 1)) {
        sink_.error(ptr,
                    "colors " + in_quotes(col.name) + " can take " + "xyz"[c] + " components in [" + shortest_double(lo) + ", " +
                        shortest_double(hi) + "]",
                    "colour components within [0, 1]: a static param whose values are, or a param with \"min\" and \"max\" within [0, 1]");
        return;
      }
    }
  }

  // Cycles (through named nodes) and graph depth, without recursion: a named chain can be long.
  void check_graph() {
    std::size_t n = scene_.nodes.size();
    std::vector<std::uint8_t> state(n, 0);  // 0 new, 1 on stack, 2 done
    std::vector<std::size_t> depth(n, 0);
    std::vector<double> uses(n, 0);  // node uses below and including each node, per path (saturates far above the limit)
    std::vector<std::vector<int>> adj(n);
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& f : scene_.nodes[i].fields) adj[i].insert(adj[i].end(), f.children.begin(), f.children.end());
    for (std::size_t start = 0; start < n; ++start) {
      if (state[start]) continue;
      std::vector<std::pair<std::size_t, std::size_t>> stack{{start, 0}};  // node, next child
      state[start] = 1;
      while (!stack.empty()) {
        auto& [node, next] = stack.back();
        const auto& k = adj[node];
        if (next < k.size()) {
          std::size_t c = static_cast<std::size_t>(k[next++]);
          if (state[c] == 1) {
            std::string cycle;
            bool on = false;
            for (const auto& [s, _] : stack) {
              if (s == c) on = true;
              if (on && !scene_.nodes[s].name.empty()) cycle += scene_.nodes[s].name + " -> ";
            }
            cycle += scene_.nodes[c].name;
            sink_.error(scene_.nodes[c].pointer, "the scene graph has a cycle: " + cycle,
                        "a scene is acyclic: a node may not contain itself");
            return;
          }
          if (state[c] == 0) {
            state[c] = 1;
            stack.push_back({c, 0});
          }
          continue;
        }
        std::size_t d = 0;
        double below = 0;
        for (int c : k) d = std::max(d, depth[c]), below += uses[static_cast<std::size_t>(c)];
        depth[node] = d + 1;
        uses[node] = std::min(1 + copies(scene_.nodes[node]) * below, 1e300);
        state[node] = 2;
        stack.pop_back();
      }
    }
    if (scene_.root >= 0 && depth[scene_.root] > kMaxGraphDepth)
      sink_.error("/root", "the scene graph is " + std::to_string(depth[scene_.root]) + " nodes deep",
                  "at most " + std::to_string(kMaxGraphDepth) + " levels of nesting");
    if (scene_.root >= 0 && uses[static_cast<std::size_t>(scene_.root)] > static_cast<double>(kMaxExpandedNodes))
      sink_.error("/root",
                  "the scene graph expands to " + shortest_double(uses[static_cast<std::size_t>(scene_.root)]) +
                      " node uses (a node counts once per path from the root that reaches it, an iterate body once per copy)",
                  "at most " + std::to_string(kMaxExpandedNodes) + " node uses; share fewer nodes in more than one place, or use "
                  "repeat or instances, whose children are evaluated once");
  }

  // How many times a node's children are lowered: an iterate's count (static by validation), else 1.
  double copies(const SceneNode& n) const {
    if (n.kind->id != KindId::Iterate) return 1;
    const auto& count = n.fields[static_cast<std::size_t>(n.kind->field("count") - n.kind->fields.data())].scalars;
    if (count.size() != 1) return 1;
    const Scalar& c = count[0];
    if (c.param < 0) return std::max(1.0, c.literal);
    const auto& p = scene_.params[static_cast<std::size_t>(c.param)];
    return p.default_value.empty() ? 1.0 : std::max(1.0, p.default_value[0]);
  }
};

}  // namespace

bool validate_scene(const json& doc, DiagnosticSink& sink, Scene& out) {
  out.file = sink.file();
  try {
    Validator(doc, sink, out).run();
  } catch (const InputRejected&) {
  }
  return !sink.has_errors();
}

}  // namespace sdfc
