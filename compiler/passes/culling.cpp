// Builds the culling plan (passes/culling.h) from the bounds analysis: a binary hierarchy over each
// large union's children, split at the median of the children's box centres along the widest axis
// (unions) or at the middle of the child list (smooth unions, whose order is kept).
#include "passes/culling.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "passes/pass.h"

namespace sdfc {

namespace {

constexpr double kUnboundedSide = 1e30;

// Children with more shape nodes below them than this are tested one by one; cheaper children are
// tested in pairs, as a box test costs about as much as a translated primitive.
constexpr std::size_t kExpensiveChild = 6;

// Something to test a point against: a finite side, or nowhere (an empty instances node).
bool has_box(const Bounds& b) { return b.any_side() || b.empty; }

CullBox to_float(const Bounds& b) {
  CullBox c;
  if (b.empty) {  // nowhere: a box no point is near (1e18: its distance squared stays a float)
    c.lo = {1e18f, 1e18f, 1e18f};
    c.hi = {1e18f, 1e18f, 1e18f};
    c.always = false;
    return c;
  }
  c.always = !b.any_side();
  double size = 1;
  for (int a = 0; a < 3; ++a)
    for (double v : {b.lo[a], b.hi[a]})
      if (std::isfinite(v)) size = std::max(size, std::fabs(v));
  // A margin for the float rounding of the test and of the children (a few hundred ulps of the
  // box's magnitude), then outward rounding to float.
  double pad = 1e-5 * size;
  for (std::size_t a = 0; a < 3; ++a) {
    double lo = std::isfinite(b.lo[a]) ? b.lo[a] - pad : -kUnboundedSide;
    double hi = std::isfinite(b.hi[a]) ? b.hi[a] + pad : kUnboundedSide;
    float flo = static_cast<float>(lo), fhi = static_cast<float>(hi);
    if (flo > lo) flo = std::nextafter(flo, -FLT_MAX);
    if (fhi < hi) fhi = std::nextafter(fhi, FLT_MAX);
    c.lo[a] = flo, c.hi[a] = fhi;
  }
  // Growth rounded down: the test may only under-estimate how far a child is.
  float g = static_cast<float>(b.growth);
  if (g > b.growth) g = std::nextafter(g, 0.0f);
  c.growth = g;
  return c;
}

struct Builder {
  const std::vector<Bounds>& kid_bounds;  // per position in the node's kids
  const std::vector<std::size_t>& kid_cost;
  bool reorder;
  UnionCulling& out;

  Bounds range_bounds(std::uint32_t begin, std::uint32_t end) const {
    Bounds b = kid_bounds[out.order[begin]];
    for (std::uint32_t i = begin + 1; i < end; ++i) b = hull(b, kid_bounds[out.order[i]]);
    return b;
  }
  bool splits(std::uint32_t begin, std::uint32_t end) const {
    if (end - begin > 2) return true;
    if (end - begin < 2) return false;
    return kid_cost[out.order[begin]] > kExpensiveChild || kid_cost[out.order[begin + 1]] > kExpensiveChild;
  }
  // Builds the group over order[begin, end) and returns its index. An explicit work list rather
  // than recursion would not be shorter; the depth is log2 of the child count.
  std::int32_t build(std::uint32_t begin, std::uint32_t end) {
    auto index = static_cast<std::int32_t>(out.groups.size());
    out.groups.push_back({begin, end, -1, -1, to_float(range_bounds(begin, end))});
    auto boxed = [&](std::uint32_t i) { return has_box(kid_bounds[out.order[i]]); };
    std::uint32_t first_boxed = begin;
    while (reorder && first_boxed < end && !boxed(first_boxed)) ++first_boxed;
    if (reorder && first_boxed == end) return index;  // none has a box: evaluated together
    if (!splits(begin, end)) return index;
    std::uint32_t mid = begin + (end - begin) / 2;
    if (reorder && first_boxed > begin) {
      mid = first_boxed;  // the children without a box (first in the order) apart from the rest
    } else if (reorder) {
      // Median split along the widest spread of the children's box centres.
      auto centre = [&](std::uint32_t kid, int a) {
        const Bounds& b = kid_bounds[kid];
        return b.empty || !b.bounded(a) ? 0.0 : 0.5 * (b.lo[a] + b.hi[a]);
      };
      int axis = 0;
      double widest = -1;
      for (int a = 0; a < 3; ++a) {
        double lo = kInf, hi = -kInf;
        for (std::uint32_t i = begin; i < end; ++i) lo = std::min(lo, centre(out.order[i], a)), hi = std::max(hi, centre(out.order[i], a));
        if (hi - lo > widest) widest = hi - lo, axis = a;
      }
      std::nth_element(out.order.begin() + begin, out.order.begin() + mid, out.order.begin() + end,
                       [&](std::uint32_t x, std::uint32_t y) {
                         double cx = centre(x, axis), cy = centre(y, axis);
                         return cx < cy || (cx == cy && x < y);
                       });
    }
    std::int32_t left = build(begin, mid);
    std::int32_t right = build(mid, end);
    out.groups[static_cast<std::size_t>(index)].left = left;
    out.groups[static_cast<std::size_t>(index)].right = right;
    return index;
  }
};

// A child's shape for tables: a pre-order walk of its subtree in which each shape node gives its
// kind, attributes and arity, each constant float, vec3 or mat3 gives only its type (its value may
// differ between rows), any other value gives its node id (the rows must share it), and a node met
// again gives a back-reference, so that rows with one key also share nodes alike. `constants` are
// the first-met constants in walk order: a row's values for the columns.
struct ChildShape {
  std::string key;
  std::vector<NodeId> constants;
};

bool shape_of(const Module& m, const CullPlan& plan, NodeId child, ChildShape& out) {
  std::map<NodeId, std::size_t> seen;
  std::vector<NodeId> pending{child};
  std::size_t shapes = 0;
  auto token = [&](NodeId id) -> bool {
    auto [it, fresh] = seen.emplace(id, seen.size());
    if (!fresh) {
      out.key += "r" + std::to_string(it->second) + " ";
      return false;
    }
    return true;
  };
  while (!pending.empty()) {
    NodeId id = pending.back();
    pending.pop_back();
    if (!token(id)) continue;
    const Node& n = m.node(id);
    // Nested culling has code of its own; positions are arrays (not table columns).
    if (plan.index[id] >= 0 || n.kind() == KindId::Instances) return false;
    if (++shapes > kMaxTableChildNodes) return false;
    out.key += "s" + std::to_string(n.op) + ":";
    for (auto a : n.attrs) out.key += std::to_string(a) + ",";
    out.key += std::to_string(n.args.size()) + "," + std::to_string(n.kids.size()) + " ";
    for (NodeId a : n.args) {
      if (!token(a)) continue;
      const Node& v = m.node(a);
      if (v.is_const() && (v.type == ValueType::Float || v.type == ValueType::Vec3 || v.type == ValueType::Mat3)) {
        out.key += "c" + std::to_string(static_cast<int>(v.type)) + " ";
        out.constants.push_back(a);
      } else {
        if (v.type == ValueType::Vec3Array) return false;
        out.key += "v" + std::to_string(a) + " ";
      }
    }
    for (auto k = n.kids.rbegin(); k != n.kids.rend(); ++k) pending.push_back(*k);
  }
  return true;
}

std::size_t components(ValueType t) { return t == ValueType::Float ? 1 : t == ValueType::Vec3 ? 3 : 9; }

// Fills a built table's model, columns and rows from its children's shapes.
void fill_table(const Module& m, const Node& n, const std::vector<ChildShape>& shapes, const UnionCulling& u, UnionTable& t) {
  const ChildShape& model = shapes[u.order[t.begin]];
  t.model = n.kids[u.order[t.begin]];
  std::vector<bool> varies(model.constants.size(), false);
  for (std::uint32_t r = t.begin; r < t.end; ++r)
    for (std::size_t c = 0; c < varies.size(); ++c) varies[c] = varies[c] || shapes[u.order[r]].constants[c] != model.constants[c];
  std::vector<std::size_t> used;
  for (std::size_t c = 0; c < varies.size(); ++c) {
    if (!varies[c]) continue;
    ValueType type = m.node(model.constants[c]).type;
    t.columns.push_back({model.constants[c], type, t.stride});
    t.stride += static_cast<std::uint32_t>(components(type));
    used.push_back(c);
  }
  for (std::uint32_t r = t.begin; r < t.end; ++r)
    for (std::size_t c : used)
      for (double v : m.node(shapes[u.order[r]].constants[c]).data) t.data.push_back(static_cast<float>(v));
}

}  // namespace

std::size_t instance_group_size(std::size_t max_count) {
  auto s = static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(max_count))));
  return std::clamp<std::size_t>(s, 4, 32);
}

namespace {
template <typename P>
std::vector<float> group_boxes(const P* pos, std::size_t count, std::size_t size, std::size_t groups) {
  std::vector<float> out(groups * 6, 1e18f);
  for (std::size_t g = 0; g < groups; ++g) {
    std::size_t first = g * size, last = std::min(count, first + size);
    if (first >= last) continue;
    for (std::size_t a = 0; a < 3; ++a) {
      double lo = kInf, hi = -kInf;
      for (std::size_t i = first; i < last; ++i) {
        double v = static_cast<double>(pos[3 * i + a]);
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
      // Padded as the union boxes are, and beyond the float rounding of adding the child's box.
      double pad = 1e-5 * std::max({1.0, std::fabs(lo), std::fabs(hi)});
      float flo = static_cast<float>(lo - pad), fhi = static_cast<float>(hi + pad);
      if (flo > lo - pad) flo = std::nextafter(flo, -FLT_MAX);
      if (fhi < hi + pad) fhi = std::nextafter(fhi, FLT_MAX);
      out[6 * g + a] = flo;
      out[6 * g + 3 + a] = fhi;
    }
  }
  return out;
}
}  // namespace

std::vector<float> instance_group_boxes(const float* p, std::size_t count, std::size_t size, std::size_t groups) {
  return group_boxes(p, count, size, groups);
}
std::vector<float> instance_group_boxes(const double* p, std::size_t count, std::size_t size, std::size_t groups) {
  return group_boxes(p, count, size, groups);
}

std::vector<std::size_t> spatial_order(const std::vector<double>& pos) {
  std::size_t n = pos.size() / 3;
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], pos[3 * i + a]), hi[a] = std::max(hi[a], pos[3 * i + a]);
  // 10 bits per axis, interleaved.
  auto spread = [](std::uint64_t v) {
    std::uint64_t r = 0;
    for (int b = 0; b < 10; ++b) r |= ((v >> b) & 1u) << (3 * b);
    return r;
  };
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c = 0;
    for (int a = 0; a < 3; ++a) {
      double span = hi[a] - lo[a];
      double t = span > 0 && std::isfinite(span) ? (pos[3 * i + a] - lo[a]) / span : 0.0;
      auto cell = static_cast<std::uint64_t>(std::clamp(t, 0.0, 1.0) * 1023.0);
      c |= spread(cell) << a;
    }
    code[i] = c;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return code[a] < code[b]; });
  return order;
}

namespace {

// A hard union's order and hierarchies: children of one shape, at least kMinTableRows of them, go
// into tables (after the children written out, one table after another); the rest are written out,
// those without a box first (they are evaluated anyway, and the first seeds the value).
void plan_union_tables(const Module& m, const CullPlan& plan, const Node& n, const std::vector<Bounds>& kid_bounds, bool tables_on,
                       Builder& b, UnionCulling& u) {
  std::vector<ChildShape> shapes(n.kids.size());
  std::map<std::string, std::vector<std::uint32_t>> by_key;  // ordered: the plan is deterministic
  for (std::uint32_t i = 0; tables_on && i < n.kids.size(); ++i)
    if (shape_of(m, plan, n.kids[i], shapes[i])) by_key[shapes[i].key].push_back(i);
  std::vector<bool> tabled(n.kids.size(), false);
  std::vector<std::vector<std::uint32_t>> tables;
  for (auto& [key, rows] : by_key) {
    if (rows.size() < kMinTableRows) continue;
    for (std::uint32_t i : rows) tabled[i] = true;
    tables.push_back(rows);
  }
  // Sorted by first child, so that the tables' order follows the scene's.
  std::sort(tables.begin(), tables.end());
  std::vector<std::uint32_t> written;
  for (std::uint32_t i = 0; i < n.kids.size(); ++i)
    if (!tabled[i]) written.push_back(i);
  if (written.empty()) {  // the first child seeds the value, written out
    written.push_back(tables[0].front());
    tables[0].erase(tables[0].begin());
  }
  std::stable_partition(written.begin(), written.end(), [&](std::uint32_t i) { return !has_box(kid_bounds[i]); });
  u.order = written;
  if (written.size() > 1) u.roots.push_back(b.build(1, static_cast<std::uint32_t>(written.size())));
  for (auto& rows : tables) {
    std::stable_partition(rows.begin(), rows.end(), [&](std::uint32_t i) { return !has_box(kid_bounds[i]); });
    UnionTable t;
    t.begin = static_cast<std::uint32_t>(u.order.size());
    u.order.insert(u.order.end(), rows.begin(), rows.end());
    t.end = static_cast<std::uint32_t>(u.order.size());
    std::size_t first_group = u.groups.size();
    t.root = b.build(t.begin, t.end);
    // One growth for the whole table (its loop tests every box alike): the smallest.
    float growth = 1.0f;
    for (std::size_t g = first_group; g < u.groups.size(); ++g) growth = std::min(growth, u.groups[g].box.growth);
    for (std::size_t g = first_group; g < u.groups.size(); ++g) u.groups[g].box.growth = growth;
    fill_table(m, n, shapes, u, t);
    u.roots.push_back(t.root);
    u.tables.push_back(std::move(t));
  }
}

}  // namespace

CullPlan plan_culling(const Module& m, bool tables) {
  CullPlan plan;
  plan.index.assign(m.size(), -1);
  plan.instances_node.assign(m.size(), false);
  std::vector<Bounds> bounds = shape_bounds(m);
  // Shape nodes below each node (counting shared ones again): what a skipped child saves.
  std::vector<std::size_t> cost(m.size(), 0);
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (!n.is_shape) continue;
    cost[id] = 1;
    for (NodeId k : n.kids) cost[id] = std::min<std::size_t>(cost[id] + cost[k], 1u << 30);
  }
  // The largest blend radius of a k arg (infinite: no culling).
  auto k_max_of = [&](NodeId k_arg) {
    const Node& k = m.node(k_arg);
    if (k.is_const()) return k.data[0];
    const Param& p = m.params[static_cast<std::size_t>(k.attrs[attr::kParam])];
    return p.max.empty() ? kInf : p.max[0];
  };
  auto reach_of = [](double k_max) {
    float reach = static_cast<float>(std::max(0.0, k_max));
    return reach < k_max ? std::nextafter(reach, FLT_MAX) : reach;
  };
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (n.is_shape && n.kind() == KindId::Instances) {
      const Node& positions = m.node(n.args[0]);
      std::size_t count = positions.is_const() ? positions.data.size() / 3
                                               : m.params[static_cast<std::size_t>(positions.attrs[attr::kParam])].max_count;
      bool smooth = n.attrs[attr::kCombine] == 1;
      if (count < kMinCulledInstances || !bounds[n.kids[0]].any_side()) continue;
      if (smooth && n.attrs[attr::kInstancesKernel] == static_cast<int>(Kernel::Exponential)) continue;
      double k_max = smooth ? k_max_of(n.args[1]) : 0.0;
      if (!(k_max < 1e30)) continue;
      InstancesCulling c;
      c.group_size = instance_group_size(count);
      c.group_count = (count + c.group_size - 1) / c.group_size;
      c.child = to_float(bounds[n.kids[0]]);
      c.reach = smooth ? reach_of(k_max) : 0.0f;
      plan.index[id] = static_cast<std::int32_t>(plan.instances.size());
      plan.instances_node[id] = true;
      plan.instances.push_back(c);
      continue;
    }
    if (!n.is_shape || n.kids.size() < kMinCulledChildren) continue;
    bool smooth = n.kind() == KindId::SmoothUnion;
    if (n.kind() != KindId::Union && !smooth) continue;
    UnionCulling u;
    if (smooth) {
      // The exponential kernel blends every child everywhere: skipping one changes the value.
      if (n.attrs[attr::kKernel] == static_cast<int>(Kernel::Exponential)) continue;
      double k_max = k_max_of(n.args[0]);
      if (!(k_max < 1e30)) continue;
      u.reach = reach_of(k_max);
    }
    std::vector<Bounds> kid_bounds;
    std::vector<std::size_t> kid_cost;
    std::size_t boxed = 0;
    for (NodeId k : n.kids) {
      kid_bounds.push_back(bounds[k]);
      kid_cost.push_back(cost[k]);
      boxed += has_box(bounds[k]);
    }
    if (boxed < 2) continue;
    u.order.resize(n.kids.size());
    std::iota(u.order.begin(), u.order.end(), 0u);
    Builder b{kid_bounds, kid_cost, !smooth, u};
    if (smooth) {
      u.roots.push_back(b.build(1, static_cast<std::uint32_t>(u.order.size())));
    } else {
      plan_union_tables(m, plan, n, kid_bounds, tables, b, u);
    }
    plan.index[id] = static_cast<std::int32_t>(plan.unions.size());
    plan.unions.push_back(std::move(u));
  }
  return plan;
}

}  // namespace sdfc
