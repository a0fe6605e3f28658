#pragma once
// Checks shared by the readers of the scene file's parts (nodes and params, the render block).
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/diagnostics.h"

namespace sdfc {

// One error per key of `obj` not in `allowed`, with a did-you-mean and the allowed list. `what`
// names the object in the message ("in sphere"), or is empty.
void report_unknown_keys(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr,
                         const std::vector<std::string>& allowed, const std::string& what);

// Optional fields of a settings object: absent leaves `out` alone and returns true; a present value
// of the wrong type or outside [lo, hi] ((lo, hi] with lo_open) is reported and returns false.
bool read_number(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key, double& out,
                 double lo, double hi, bool lo_open);
bool read_triple(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key,
                 std::array<double, 3>& out, double lo, double hi);
// A JSON number (a double) is a finite float when it rounds to one: magnitudes below 0x1.ffffffp127
// (3.4028235e38, the spec's spelling of the largest float, rounds to it). It underflows when it is
// not zero but rounds to zero or a subnormal float (1.17549435e-38, the smallest normal float, is
// fine). Call underflows_float only on finite floats.
inline bool is_finite_float(double v) { return std::isfinite(v) && std::fabs(v) < 0x1.ffffffp127; }
inline bool underflows_float(double v) {
  return v != 0.0 && std::fabs(static_cast<float>(v)) < std::numeric_limits<float>::min();
}

// A JSON value as a message quotes it: a number in its shortest round-trip spelling ("1000000", not
// "1000000.0" or "1e+06"), anything else as JSON.
std::string value_text(const nlohmann::json& j);

// True when `key` is present and an object; reports it when present but not an object.
bool read_object(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key);

}  // namespace sdfc
