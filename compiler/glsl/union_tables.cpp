// Union tables (passes/culling.h, UnionTable) in GLSL: the rows' constants and the table's hierarchy
// as vec4 data (in the tables' texture, or const arrays: GlslWriter::table_array, TableData), and
// the model child's code once, inside a loop that walks the hierarchy depth first without a stack
// (each box carries the index to skip to when it is out of reach).
#include <algorithm>
#include <functional>

#include "glsl/emit.h"
#include "support/float_format.h"

namespace sdfc {

namespace {

// The table's hierarchy in depth-first order, two vec4 per box: (lower corner, skip) and (upper
// corner, -1) for an inner box, whose subtree ends just before index `skip`; (lower corner, first
// row) and (upper corner, end row) for a leaf, rows counted from the table's first.
struct FlatBox {
  CullBox box;
  float lo_w = 0, hi_w = -1;
};

std::vector<FlatBox> flatten(const UnionCulling& plan, const UnionTable& t) {
  std::vector<FlatBox> out;
  // Entries are (group, entering): a group's skip is known when its subtree has been laid out.
  std::vector<std::pair<std::int32_t, std::size_t>> pending{{t.root, 0}};
  std::vector<std::size_t> open;  // indices in `out` of inner boxes, by pending exit markers
  while (!pending.empty()) {
    auto [gi, exit_of] = pending.back();
    pending.pop_back();
    if (gi < 0) {  // the end of the subtree of out[exit_of]
      out[exit_of].lo_w = static_cast<float>(out.size());
      continue;
    }
    const CullGroup& g = plan.groups[static_cast<std::size_t>(gi)];
    FlatBox f;
    f.box = g.box;
    if (f.box.always) {  // a box no finite point is outside of: the same test as none
      f.box.lo = {-1e30f, -1e30f, -1e30f};
      f.box.hi = {1e30f, 1e30f, 1e30f};
    }
    if (g.left < 0) {
      f.lo_w = static_cast<float>(g.begin - t.begin);
      f.hi_w = static_cast<float>(g.end - t.begin);
      out.push_back(f);
      continue;
    }
    out.push_back(f);
    pending.push_back({-1, out.size() - 1});
    pending.push_back({g.right, 0});
    pending.push_back({g.left, 0});
  }
  return out;
}

}  // namespace

Task<void> emit_union_table(GlslWriter& w, NodeId union_id, std::string p, const UnionCulling& plan, const UnionTable& t,
                            std::string acc) {
  w.use_helper("sdfc_box_distance");
  const std::string name = w.fresh("sdfc_table");
  const std::size_t rows = t.end - t.begin;
  // Rows of vec4s (the last one padded with zeros): a quarter of the reads of floats, which is
  // what a driver that indexes a constant array by a chain of selects pays for, and whole texels.
  const std::size_t quads = (t.stride + 3) / 4;
  std::function<std::string(const std::string&)> row_at;
  if (t.stride > 0) {
    std::vector<float> data(rows * quads * 4, 0.0f);
    for (std::size_t r = 0; r < rows; ++r)
      std::copy_n(t.data.begin() + static_cast<std::ptrdiff_t>(r * t.stride), t.stride, data.begin() + static_cast<std::ptrdiff_t>(r * quads * 4));
    row_at = w.table_array(name, data, union_id);
  }
  const std::vector<FlatBox> boxes = flatten(plan, t);
  std::vector<float> box_data;
  for (const FlatBox& b : boxes) {
    box_data.insert(box_data.end(), {b.box.lo[0], b.box.lo[1], b.box.lo[2], b.lo_w});
    box_data.insert(box_data.end(), {b.box.hi[0], b.box.hi[1], b.box.hi[2], b.hi_w});
  }
  auto box_at = w.table_array(name + "_boxes", box_data, union_id);

  // The model's non-constant values are shared by every row: computed once, before the loop (and
  // before the overrides, so that none of them reads a row).
  std::vector<NodeId> pending{t.model};
  std::vector<bool> seen(w.module().size(), false);
  while (!pending.empty()) {
    NodeId id = pending.back();
    pending.pop_back();
    if (seen[id]) continue;
    seen[id] = true;
    for (NodeId a : w.node(id).args)
      if (!w.node(a).is_const()) w.value(a);
    for (NodeId k : w.node(id).kids) pending.push_back(k);
  }

  const float growth = plan.groups[static_cast<std::size_t>(t.root)].box.growth;
  const std::string i = w.fresh("t"), lo = w.fresh("lo"), hi = w.fresh("hi"), near = w.fresh("near");
  const std::string r = w.fresh("r");
  w.open_block("for (int " + i + " = 0; " + i + " < " + std::to_string(boxes.size()) + ";)", union_id);
  w.statement("vec4 " + lo + " = " + box_at("2 * " + i) + ";", union_id);
  w.statement("vec4 " + hi + " = " + box_at("2 * " + i + " + 1") + ";", union_id);
  std::string d = "sdfc_box_distance(" + p + ", " + lo + ".xyz, " + hi + ".xyz)";
  if (growth != 1.0f) d = glsl_float(growth) + " * " + d;
  w.statement("bool " + near + " = " + d + " <= max(" + acc + ", 0.0);", union_id);
  w.open_block("if (" + near + " && " + hi + ".w >= 0.0)", union_id);
  w.open_block("for (int " + r + " = int(" + lo + ".w); " + r + " < int(" + hi + ".w); ++" + r + ")", union_id);
  // The row's vec4s, read once.
  std::vector<std::string> row;
  for (std::size_t q = 0; q < quads; ++q) {
    std::string index = r + (quads > 1 ? " * " + std::to_string(quads) : "") + (q ? " + " + std::to_string(q) : "");
    row.push_back(w.fresh("row"));
    w.statement("vec4 " + row.back() + " = " + row_at(index) + ";", union_id);
  }
  for (const TableColumn& c : t.columns) {
    auto at = [&](std::uint32_t k) {
      std::uint32_t o = c.offset + k;
      return row[o / 4] + "." + "xyzw"[o % 4];
    };
    std::string expr;
    if (c.type == ValueType::Float) {
      expr = at(0);
    } else if (c.type == ValueType::Vec3 && c.offset % 4 < 2) {
      expr = row[c.offset / 4] + (c.offset % 4 == 0 ? ".xyz" : ".yzw");  // within one vec4
    } else {
      expr = c.type == ValueType::Vec3 ? "vec3(" : "mat3(";
      for (std::uint32_t k = 0; k < (c.type == ValueType::Vec3 ? 3u : 9u); ++k) expr += (k ? ", " : "") + at(k);
      expr += ")";
    }
    w.override_value(c.model_value, expr);
  }
  // A point of its own: nothing emitted at `p` outside the loop may stand in for a row's code.
  std::string q = w.point(p, union_id);
  std::string di = co_await w.shape(t.model, q);
  w.clear_overrides();
  w.statement(acc + " = min(" + acc + ", " + di + ");", union_id);
  w.close_block(union_id);
  w.close_block(union_id);
  w.statement(i + " = " + near + " || " + hi + ".w >= 0.0 ? " + i + " + 1 : int(" + lo + ".w);", union_id);
  w.close_block(union_id);
}

}  // namespace sdfc
