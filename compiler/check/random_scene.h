#pragma once
// Random valid scenes for differential fuzzing. The generator reads the node kinds, their fields,
// types and ranges from the catalogue, so a kind added there is generated with no edit here; rules
// that span fields (which the catalogue does not describe) are met by validating each node and
// drawing again.
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>

namespace sdfc {

struct RandomSceneOptions {
  std::size_t max_depth = 5;          // node nesting: the root is level 1; at max_depth only leaves
  std::size_t max_children = 3;       // for node lists (at least the kind's min_children)
  double share_probability = 0.25;    // chance a child refers to an already generated named node (DAG sharing)
  double param_probability = 0.2;     // chance a float/vec3 field refers to a uniform param instead of a literal
  double edge_probability = 0.1;      // chance a numeric value is an edge value (0 where allowed, range minimum, tiny 1e-30, ...)
  // Culling's cases (passes/culling.h): chance a node list is long (8 to 24 children: a culled union
  // hierarchy), and chance a vec3_array is long (16 to 64 positions: culled instance groups). At 0
  // (the default) no draw is made for them, so the scenes of a seed stay what they were.
  double long_list_probability = 0;
  double long_array_probability = 0;
  double colour_probability = 0.1;    // chance a node carries the color member (spec/nodes.md, "Colour")
  // Chance the graph is placed far from the origin: a translate by up to 1e4 per axis at its root,
  // over a graph one level shallower (drawn from a stream of its own: other graphs stay the seed's).
  double far_probability = 0.1;
};

// A random scene that passes validation (load_scene_text in driver.h), the same JSON for a seed on
// every platform: std::mt19937_64 is specified bit for bit, the mapping to ranges is our own, and
// only exactly rounded arithmetic is used. Throws InternalError if it cannot make a valid node of
// some kind (a catalogue kind whose rules no choice of values satisfies).
nlohmann::json random_scene(std::uint64_t seed, const RandomSceneOptions& options = {});

}  // namespace sdfc
