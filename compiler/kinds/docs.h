#pragma once
// Documentation generated from the catalogue, so spec/ cannot drift from the code: the node table
// in spec/nodes.md and the JSON Schema in spec/scene.schema.json are this output (a test checks).
#include <nlohmann/json.hpp>
#include <string>

namespace sdfc {
std::string catalogue_markdown();
std::string catalogue_text();
nlohmann::json scene_json_schema();
}  // namespace sdfc
