#pragma once
// Checks shared by the readers of the scene file's parts (nodes and params, the render block).
#include <array>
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
// True when `key` is present and an object; reports it when present but not an object.
bool read_object(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr, const char* key);

}  // namespace sdfc
