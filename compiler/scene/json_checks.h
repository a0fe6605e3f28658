#pragma once
// Checks shared by the readers of the scene file's parts (nodes and params, the render block).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/diagnostics.h"

namespace sdfc {

// One error per key of `obj` not in `allowed`, with a did-you-mean and the allowed list. `what`
// names the object in the message ("in sphere"), or is empty.
void report_unknown_keys(DiagnosticSink& sink, const nlohmann::json& obj, const std::string& ptr,
                         const std::vector<std::string>& allowed, const std::string& what);

}  // namespace sdfc
