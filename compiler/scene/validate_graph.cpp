// The whole graph, once every node is read without error: cycles through named nodes, nesting depth
// and the node uses it expands to. Apart from the node checks, which see one node as it is read,
// because these need every node and its children resolved.
#include <algorithm>
#include <cstdint>

#include "scene/validate_internal.h"
#include "support/float_format.h"

namespace sdfc::validation {

// Cycles (through named nodes) and graph depth, without recursion: a named chain can be long.
void Validator::check_graph() {
  std::size_t n = scene_.nodes.size();
  std::vector<std::uint8_t> state(n, 0);  // 0 new, 1 on stack, 2 done
  std::vector<std::size_t> depth(n, 0);
  std::vector<double> uses(n, 0);  // node uses below and including each node, per path (saturates far above the limit)
  std::vector<std::vector<int>> adj(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& f : scene_.nodes[i].fields) adj[i].insert(adj[i].end(), f.children.begin(), f.children.end());
  for (std::size_t start = 0; start < n; ++start) {
    if (state[start]) continue;
    std::vector<std::pair<std::size_t, std::size_t>> stack{{start, 0}};  // node, next child
    state[start] = 1;
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      const auto& k = adj[node];
      if (next < k.size()) {
        std::size_t c = static_cast<std::size_t>(k[next++]);
        if (state[c] == 1) {
          std::string cycle;
          bool on = false;
          for (const auto& [s, _] : stack) {
            if (s == c) on = true;
            if (on && !scene_.nodes[s].name.empty()) cycle += scene_.nodes[s].name + " -> ";
          }
          cycle += scene_.nodes[c].name;
          sink_.error(scene_.nodes[c].pointer, "the scene graph has a cycle: " + cycle,
                      "a scene is acyclic: a node may not contain itself");
          return;
        }
        if (state[c] == 0) {
          state[c] = 1;
          stack.push_back({c, 0});
        }
        continue;
      }
      std::size_t d = 0;
      double below = 0;
      for (int c : k) d = std::max(d, depth[c]), below += uses[static_cast<std::size_t>(c)];
      depth[node] = d + 1;
      uses[node] = std::min(1 + copies(scene_.nodes[node]) * below, 1e300);
      state[node] = 2;
      stack.pop_back();
    }
  }
  if (scene_.root >= 0 && depth[scene_.root] > kMaxGraphDepth)
    sink_.error("/root", "the scene graph is " + std::to_string(depth[scene_.root]) + " nodes deep",
                "at most " + std::to_string(kMaxGraphDepth) + " levels of nesting");
  if (scene_.root >= 0 && uses[static_cast<std::size_t>(scene_.root)] > static_cast<double>(kMaxExpandedNodes))
    sink_.error("/root",
                "the scene graph expands to " + shortest_double(uses[static_cast<std::size_t>(scene_.root)]) +
                    " node uses (a node counts once per path from the root that reaches it, an iterate body once per copy)",
                "at most " + std::to_string(kMaxExpandedNodes) + " node uses; share fewer nodes in more than one place, or use "
                "repeat or instances, whose children are evaluated once");
}

// How many times a node's children are lowered: an iterate's count (static by validation), else 1.
double Validator::copies(const SceneNode& n) const {
  if (n.kind->id != KindId::Iterate) return 1;
  const auto& count = n.fields[static_cast<std::size_t>(n.kind->field("count") - n.kind->fields.data())].scalars;
  if (count.size() != 1) return 1;
  const Scalar& c = count[0];
  if (c.param < 0) return std::max(1.0, c.literal);
  const auto& p = scene_.params[static_cast<std::size_t>(c.param)];
  return p.default_value.empty() ? 1.0 : std::max(1.0, p.default_value[0]);
}

}  // namespace sdfc::validation
