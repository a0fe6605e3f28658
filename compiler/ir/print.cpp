#include <sstream>

#include "ir/ir.h"
#include "support/float_format.h"

namespace sdfc {

namespace {
std::string attr_text(const Node& n, const Module& m) {
  if (!n.is_shape) {
    if (n.value_op() == ValueOp::Uniform) return " $" + m.params[static_cast<std::size_t>(n.attrs[0])].name;
    return "";
  }
  switch (n.kind()) {
    case KindId::SmoothUnion:
    case KindId::SmoothIntersection:
    case KindId::SmoothSubtraction: return " kernel=" + kernel_names()[static_cast<std::size_t>(n.attrs[attr::kKernel])];
    case KindId::Mirror: {
      std::string s = " axes=";
      for (int b = 0; b < 3; ++b)
        if (n.attrs[attr::kAxes] & (1 << b)) s += "xyz"[b];
      return s;
    }
    case KindId::Instances:
      return std::string(" combine=") + (n.attrs[attr::kCombine] ? "smooth_union" : "union") +
             " kernel=" + kernel_names()[static_cast<std::size_t>(n.attrs[attr::kInstancesKernel])];
    default: return "";
  }
}
}  // namespace

std::string print_module(const Module& m, bool with_provenance) {
  std::ostringstream out;
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    std::ostringstream line;
    line << "%" << id << " = ";
    if (n.is_shape) {
      line << kind_info(n.kind()).op << attr_text(n, m);
      const auto& names = shape_arg_names(n.kind());
      for (std::size_t i = 0; i < n.args.size(); ++i) line << " " << names[i] << "=%" << n.args[i];
      if (!n.kids.empty()) {
        line << " [";
        for (std::size_t i = 0; i < n.kids.size(); ++i) line << (i ? ", " : "") << "%" << n.kids[i];
        line << "]";
      }
    } else {
      line << value_op_name(n.value_op()) << " " << value_type_name(n.type) << attr_text(n, m);
      if (n.is_const()) {
        line << " (";
        for (std::size_t i = 0; i < n.data.size(); ++i) line << (i ? ", " : "") << shortest_double(n.data[i]);
        line << ")";
      }
      for (NodeId a : n.args) line << " %" << a;
    }
    std::string text = line.str();
    if (with_provenance && !m.provenance(id).empty()) {
      if (text.size() < 56) text.resize(56, ' ');
      text += "  ; " + m.provenance(id);
    }
    out << text << "\n";
  }
  out << "root = %" << m.root << "\n";
  return out.str();
}

}  // namespace sdfc
