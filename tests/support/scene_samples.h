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

// A union (or smooth union) of n exact primitives of five kinds, each translated to a random spot
// of a 40-unit square (y within +-2): big unions for the culling and table tests.
nlohmann::json scattered_union(const std::string& op, std::size_t n, std::uint32_t seed, const std::string& kernel = "quadratic");

}  // namespace sdfc::test
