#pragma once
// Shrinking a failing scene to a small one that still fails, for bug reports from fuzzing.
#include <cstddef>
#include <functional>

#include <nlohmann/json.hpp>

namespace sdfc {

// true: the scene still shows the failure.
using FailurePredicate = std::function<bool(const nlohmann::json& scene)>;

// Greedy delta debugging on the scene JSON: repeatedly tries smaller candidates (a node replaced by
// one of its children or by a unit sphere, a node-list element dropped, a named node inlined, an
// unreferenced named node or unused param removed, a param reference replaced by its default, an
// optional field dropped, a number simplified) and keeps any that is valid (load_scene_text accepts
// it) and still fails. Stops when no candidate helps or after max_attempts predicate calls; the
// predicate is never called on `failing` itself, nor twice on the same scene. Returns the smallest
// failing scene seen (by node count, then text size), so never one larger than `failing`.
// Throws std::invalid_argument when `failing` is not a valid scene.
nlohmann::json shrink_scene(const nlohmann::json& failing, const FailurePredicate& still_fails,
                            std::size_t max_attempts = 5000);

}  // namespace sdfc
