#pragma once
// Valid sample scenes for every node kind, built from the catalogue alone: a new kind is covered by
// every suite that uses these without editing them.
#include <nlohmann/json.hpp>

#include "catalogue/catalogue.h"

namespace sdfc::test {

// A node of kind `k`; `variant` picks enum choices and axis sets, so looping over variants covers them.
nlohmann::json sample_node(const NodeKind& k, int variant);
// A whole scene whose root is sample_node(k, variant), with the params it needs.
nlohmann::json sample_scene(const NodeKind& k, int variant);
// How many variants cover every enum choice and axis set of the kind.
int variant_count(const NodeKind& k);

}  // namespace sdfc::test
