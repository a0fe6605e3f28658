// Constant folding: a value node whose operands are all constants becomes a constant, computed in
// double by the same formulas the evaluator and the shader use (eval/value_math.h).
#include "ir/value_math.h"
#include "passes/pass.h"

namespace sdfc {

Module constant_fold(const Module& m) {
  return rebuild(m, [](Module& out, Node n, NodeId, const std::string& ptr) {
    if (n.is_shape || n.args.empty()) return out.add(std::move(n), ptr);
    std::vector<const std::vector<double>*> operands;
    for (NodeId a : n.args) {
      const Node& arg = out.node(a);
      if (!arg.is_const()) return out.add(std::move(n), ptr);
      operands.push_back(&arg.data);
    }
    return out.constant(n.type, apply_value_op(n.value_op(), operands), ptr);
  });
}

}  // namespace sdfc
