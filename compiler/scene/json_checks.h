#pragma once
// Checks shared by the readers of the scene file's parts (nodes and params, the render and physics
// blocks): each check, and the text of its diagnostic, is written once here.
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/diagnostics.h"

namespace sdfc {

// One error per key of `obj` not in `allowed`, with a did-you-mean and the allowed list. `what`
// names the object in the message ("in sphere"), or is empty.
void report_unknown_keys(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr,
                         const std::vector<std::string>& allowed, const std::string& what = "");

// Optional fields of a settings object: absent leaves `out` alone and returns true; a present value
// of the wrong type or outside [lo, hi] ((lo, hi] with lo_open) is reported and returns false.
bool read_number(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key, double& out,
                 double lo, double hi, bool lo_open = false);
bool read_triple(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key,
                 std::array<double, 3>& out, double lo, double hi);
// How a diagnostic quotes the value it rejects. The render and physics readers quoted it differently
// before they shared these checks, and their diagnostics stay byte-identical (issue 27): None writes
// "cull is not a boolean", Json the value as JSON ("max_steps 1.0 is not allowed"), Shortest as
// value_text ("max_steps_per_advance 1 is not allowed" for 1.0).
enum class QuoteValue { None, Json, Shortest };
// Optional whole-number field in [lo, hi]: absent leaves `out` alone and returns true; any other
// value (a fraction, a number outside, another type) is reported and returns false. `range_note`
// follows the allowed range in the diagnostic.
bool read_integer(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key, int& out,
                  long long lo, long long hi, QuoteValue quote, const std::string& range_note = "");
// Optional boolean field: absent leaves `out` alone; a value of another type is reported with
// `allowed` (what true and false mean there).
bool read_boolean(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key, bool& out,
                  QuoteValue quote, const std::string& allowed);
// A top-level settings block, "render" or "physics" (`name`), at /NAME: null is no block (true, with
// `read` not called); anything but an object is reported with `contents` as what is allowed; an
// object is read by `read`, given the block's pointer. True when the block added no error.
bool read_settings_block(const nlohmann::json& block, DiagnosticSink& sink, const std::string& name,
                         const std::string& contents, const std::function<void(const std::string& ptr)>& read);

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
