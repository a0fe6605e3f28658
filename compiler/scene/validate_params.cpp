// The "params" object: each param's name, type, bounds, default, max_count and animate. Apart from
// the nodes because params are read first and stand alone: nothing here looks at a node, and the
// node checks see only the params this file pushed (or the names it marked invalid).
#include <cmath>
#include <limits>

#include "scene/json_checks.h"
#include "scene/validate_internal.h"
#include "support/float_format.h"

namespace sdfc::validation {

bool Validator::bound_list(const json& j, const std::string& ptr, std::size_t n, std::vector<double>& out,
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

void Validator::read_params(const json& j) {
  if (!is_name_map(j, "params", "params")) return;
  for (auto it = j.begin(); it != j.end(); ++it) {
    std::string ptr = pointer_join("/params", it.key());
    Param p;
    p.name = it.key();
    p.pointer = ptr;
    invalid_params_.insert(p.name);  // until it is pushed below: uses of it are not reported again
    if (!check_name(p.name, ptr, "param")) continue;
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
bool Validator::read_animate(const json& a, const std::string& ptr, Param& p) {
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

}  // namespace sdfc::validation
