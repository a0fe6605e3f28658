// The catalogue's table: one entry per kind, from the define_kind specialization in its kind file,
// in KindId order. kind_ids.h (generated from the kind files' SDFC_KIND lines) lists them, so a new
// kind file is all a new kind needs; a kind it lists without a definition does not link.
#include <algorithm>
#include <map>

#include "kinds/kind_api.h"
#include "support/diagnostics.h"

namespace sdfc {

#define SDFC_DECLARE(id, name, number) template <> NodeKind define_kind<KindId::id>();
SDFC_NODE_KINDS(SDFC_DECLARE)
#undef SDFC_DECLARE

namespace {

// What lowering makes of a kind's fields unless the kind says otherwise: its number fields, in order.
std::vector<std::string> default_ir_args(const NodeKind& k) {
  std::vector<std::string> names;
  for (const auto& f : k.fields)
    if (f.type == FieldType::Float || f.type == FieldType::Vec3 || f.type == FieldType::CountVec3 || f.type == FieldType::Count)
      names.push_back(f.name);
  return names;
}

std::uint32_t colour_mask(const NodeKind& k) {
  std::uint32_t mask = 0;
  for (const auto& name : k.colour_args) {
    auto it = std::find(k.ir_args.begin(), k.ir_args.end(), name);
    if (it == k.ir_args.end()) throw InternalError(k.op + "'s colour arg " + name + " is none of its args");
    mask |= 1u << (it - k.ir_args.begin());
  }
  return mask;
}

// One function per kind (each define_kind), so that no single frame holds every entry's temporaries:
// under AddressSanitizer (no stack slot reuse) one function for all of them needed more than a
// 64 KiB thread stack the first time a small-stack thread looked a kind up.
std::vector<NodeKind> build() {
  std::vector<NodeKind> v;
  v.reserve(kKindCount);
#define SDFC_DEFINE(kind_id, name, number)                                                     \
  v.push_back(define_kind<KindId::kind_id>());                                                 \
  if (v.back().id != KindId::kind_id || v.back().op != (name))                                 \
    throw InternalError("the kind file of " + std::string(name) + " defines " + v.back().op);  \
  if (!v.back().ir_args_set) v.back().ir_args = default_ir_args(v.back());                     \
  v.back().colour_arg_mask = colour_mask(v.back());
  SDFC_NODE_KINDS(SDFC_DEFINE)
#undef SDFC_DEFINE
  return v;
}

}  // namespace

const std::vector<NodeKind>& catalogue() {
  static const std::vector<NodeKind> table = [] {
    auto t = build();
    // kind_info() indexes the table by KindId, so the table must list kinds in KindId order.
    if (t.size() != kKindCount) throw InternalError("catalogue size does not match SDFC_NODE_KINDS");
    for (std::size_t i = 0; i < t.size(); ++i)
      if (static_cast<std::size_t>(t[i].id) != i) throw InternalError("catalogue out of order at " + t[i].op);
    return t;
  }();
  return table;
}

const NodeKind& kind_info(KindId id) { return catalogue()[static_cast<std::size_t>(id)]; }

const NodeKind* find_kind(const std::string& op) {
  static const std::map<std::string, const NodeKind*> by_name = [] {
    std::map<std::string, const NodeKind*> m;
    for (const auto& k : catalogue()) m[k.op] = &k;
    return m;
  }();
  auto it = by_name.find(op);
  return it == by_name.end() ? nullptr : it->second;
}

std::vector<std::string> kind_names() {
  std::vector<std::string> names;
  for (const auto& k : catalogue()) names.push_back(k.op);
  return names;
}

}  // namespace sdfc
