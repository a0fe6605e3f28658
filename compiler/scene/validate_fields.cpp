// One node field's value, by its catalogue type: numbers and counts, vec3s, axes, enums, array
// params, and {"param": NAME} references with every value the param can take held to the field's
// range. Apart from the node walk (validate_nodes.cpp): each check here sees one field alone.
#include <algorithm>
#include <cmath>

#include "scene/json_checks.h"
#include "scene/validate_internal.h"
#include "support/float_format.h"

namespace sdfc::validation {

// {"param": NAME} → the param's index, or -1 after reporting.
int Validator::param_ref(const json& j, const std::string& ptr) {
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
bool Validator::param_in_range(const Param& p, int component, const Range& r, const std::string& ptr, const std::string& field) {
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

bool Validator::scalar(const json& j, const std::string& ptr, const FieldSpec& spec, Scalar& out, bool whole) {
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

// Any other field.
void Validator::read_field(const json& j, const std::string& ptr, const FieldSpec& spec, FieldValue& fv) {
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

}  // namespace sdfc::validation
