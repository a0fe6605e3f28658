#include "scene/json_checks.h"

#include <algorithm>

namespace sdfc {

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

}  // namespace sdfc
