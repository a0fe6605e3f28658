// The field without its colours: every color node becomes its child and instances lose their
// colours. The distance function is written from this (a colour changes no distance, and sceneSDF
// stays the code an uncoloured scene gets); the colour function from the module before it.
#include "passes/pass.h"

namespace sdfc {

Module without_colour(const Module& m) {
  Module out = rebuild(m, [](Module& o, Node n, NodeId, const std::string& pointer) {
    if (n.is_shape && n.kind() == KindId::Color) return n.kids[0];
    if (n.is_shape && n.kind() == KindId::Instances && n.args.size() > 2) n.args.resize(2);
    return o.add(std::move(n), pointer);
  });
  verify_module(out, "without-colour");
  return eliminate_dead_nodes(out);
}

}  // namespace sdfc
