#include "scene/json_checks.h"

#include <algorithm>
#include <cmath>

#include "support/float_format.h"

namespace sdfc {

using json = nlohmann::json;

void report_unknown_keys(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr,
                         const std::vector<std::string>& allowed, const std::string& what) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    std::string hint = did_you_mean(it.key(), allowed);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    sink.error(pointer_join(ptr, it.key()),
               "unknown field \"" + it.key() + "\"" + (what.empty() ? "" : " in " + what) +
                   (hint.empty() ? "" : "; did you mean \"" + hint + "\"?"),
               "allowed: " + list);
  }
}

bool read_number(DiagnosticSink& sink, const json& obj, const std::string& ptr, const char* key, double& out, double lo,
            double hi, bool lo_open) {
  if (!obj.contains(key)) return true;
  const auto& j = obj[key];
  std::string p = pointer_join(ptr, key);
  if (!j.is_number()) {
    sink.error(p, std::string(key) + " is not a number", "a number");
    return false;
  }
  double v = j.get<double>();
  if (!std::isfinite(v) || (lo_open ? v <= lo : v < lo) || v > hi) {
    sink.error(p, std::string(key) + " " + shortest_double(v) + " is out of range",
               std::string(lo_open ? "> " : ">= ") + shortest_double(lo) + " and <= " + shortest_double(hi));
    return false;
  }
  out = v;
  return true;
}

std::string value_text(const json& j) {
  if (j.is_number_integer()) return j.dump();
  if (j.is_number()) return shortest_double(j.get<double>());
  return j.dump();
}

bool read_triple(DiagnosticSink& sink, const json& obj, const std::string& ptr, const char* key, std::array<double, 3>& out,
            double lo, double hi) {
  if (!obj.contains(key)) return true;
  const auto& j = obj[key];
  std::string p = pointer_join(ptr, key);
  if (!j.is_array() || j.size() != 3) {
    sink.error(p, std::string(key) + " is not an array of 3 numbers", "[x, y, z]");
    return false;
  }
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>()) || j[i].get<double>() < lo || j[i].get<double>() > hi) {
      sink.error(pointer_join(p, i), "component " + (j[i].is_number() ? shortest_double(j[i].get<double>()) : j[i].dump()) + " is not allowed",
                 "a number from " + shortest_double(lo) + " to " + shortest_double(hi));
      return false;
    }
    v[i] = j[i].get<double>();
  }
  out = v;
  return true;
}

namespace {

std::string quoted(const json& j, QuoteValue quote) {
  switch (quote) {
    case QuoteValue::None: return "";
    case QuoteValue::Json: return " " + j.dump();
    case QuoteValue::Shortest: return " " + value_text(j);
  }
  return "";
}

}  // namespace

bool read_integer(DiagnosticSink& sink, const json& obj, const std::string& ptr, const char* key, int& out, long long lo,
                  long long hi, QuoteValue quote, const std::string& range_note) {
  if (!obj.contains(key)) return true;
  const auto& j = obj[key];
  if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi) {
    sink.error(pointer_join(ptr, key), std::string(key) + quoted(j, quote) + " is not allowed",
               "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + range_note);
    return false;
  }
  out = static_cast<int>(j.get<long long>());
  return true;
}

bool read_boolean(DiagnosticSink& sink, const json& obj, const std::string& ptr, const char* key, bool& out,
                  QuoteValue quote, const std::string& allowed) {
  if (!obj.contains(key)) return true;
  const auto& j = obj[key];
  if (!j.is_boolean()) {
    sink.error(pointer_join(ptr, key), std::string(key) + quoted(j, quote) + " is not a boolean", allowed);
    return false;
  }
  out = j.get<bool>();
  return true;
}

bool read_settings_block(const json& block, DiagnosticSink& sink, const std::string& name, const std::string& contents,
                         const std::function<void(const std::string& ptr)>& read) {
  const std::size_t errors_before = sink.error_count();
  if (block.is_null()) return true;
  const std::string ptr = "/" + name;
  if (!block.is_object()) {
    sink.error(ptr, "\"" + name + "\" is not an object", contents);
    return false;
  }
  read(ptr);
  return sink.error_count() == errors_before;
}

bool read_object(DiagnosticSink& sink, const json& obj, const std::string& ptr, const char* key) {
  if (!obj.contains(key)) return false;
  if (!obj[key].is_object()) {
    sink.error(pointer_join(ptr, key), std::string(key) + " is not an object", "an object");
    return false;
  }
  return true;
}

}  // namespace sdfc
