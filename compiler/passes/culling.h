#pragma once
// The culling plan: for each union and polynomial smooth union with enough children, a hierarchy of
// boxes over its children (from the bounds analysis) that the generated code (glsl/shape_glsl.cpp)
// and the evaluator (eval/eval.cpp) both walk, so they cull alike. A group of children is evaluated
// only where
//
//     growth * distance(p, group box) <= max(best + reach, 0)
//
// best being the union's value so far and reach 0 for a union, k for a smooth union (beyond it the
// blend is exactly the minimum). Values are then identical to the unculled ones for hard unions of
// exact children and for polynomial smooth unions (spec/nodes.md, "Culling").
#include <array>
#include <cstdint>
#include <vector>

#include "ir/ir.h"

namespace sdfc {

// A group's box in float, as both the shader and the float evaluator test it: rounded outward and
// padded; an unbounded side is +-1e30 (no float overflow in the test).
struct CullBox {
  std::array<float, 3> lo{}, hi{};
  float growth = 1.0f;
  bool always = true;  // nothing to test: the group is evaluated unconditionally
};

struct CullGroup {
  std::uint32_t begin = 0, end = 0;    // positions in UnionCulling::order
  std::int32_t left = -1, right = -1;  // child groups; both -1 at a leaf
  CullBox box;
};

// A run of a union's children that share one shape (the same kinds, structure and non-constant
// values, differing only in constants): the generated code holds their differing constants in a
// const array, one row per child, and evaluates them by one copy of the model child's code in a loop
// over the table's hierarchy, so code size and driver compile time do not grow with the rows
// (spec/nodes.md, "Union tables"). The evaluator walks a table's hierarchy as groups like any other
// (given the compile's plan, eval/eval.h); planning for itself it has no tables.
struct TableColumn {
  NodeId model_value = kNoNode;  // the model child's constant that this column replaces
  ValueType type = ValueType::Float;
  std::uint32_t offset = 0;  // first float of the column in a row
};

struct UnionTable {
  std::uint32_t begin = 0, end = 0;  // its rows: positions order[begin, end)
  std::int32_t root = -1;            // its hierarchy's root group (one of UnionCulling::roots)
  NodeId model = kNoNode;            // the child whose code is emitted once (kids[order[begin]])
  std::vector<TableColumn> columns;  // the model's constants that differ between rows
  std::uint32_t stride = 0;          // floats per row
  std::vector<float> data;           // rows * stride floats, in row order
};

struct UnionCulling {
  // Positions into the node's kids, in evaluation order. order[0] seeds the value unconditionally;
  // the hierarchies in `roots` cover order[1..], visited in turn: first the children that are
  // written out one by one, then each table's. A union's children are reordered so that groups
  // are compact in space (min is exact in any order); a smooth union keeps its order (its left fold
  // depends on it) and has no tables.
  std::vector<std::uint32_t> order;
  std::vector<CullGroup> groups;
  std::vector<std::int32_t> roots;
  std::vector<UnionTable> tables;
  float reach = 0;  // the test's allowance: 0 for a union, the largest k for a smooth union
  const UnionTable* table_at(std::int32_t root) const {
    for (const auto& t : tables)
      if (t.root == root) return &t;
    return nullptr;
  }
};

// Instances: the positions in contiguous groups of group_size (in array order, so the fold's order
// is kept), each tested by the box of its positions grown by the child's box. The group boxes of a
// param's positions are a uniform the runtime fills (instance_group_boxes) whenever it sets the
// positions; a static array's are constants.
struct InstancesCulling {
  std::size_t group_size = 0, group_count = 0;  // groups over max_count (a param) or the count
  CullBox child;                                 // the child's box around its own origin
  float reach = 0;
};

struct CullPlan {
  std::vector<std::int32_t> index;  // per IR node: into `unions` or `instances`, or -1 (not culled)
  std::vector<UnionCulling> unions;
  std::vector<InstancesCulling> instances;
  const UnionCulling* find(NodeId id) const {
    return id < index.size() && index[id] >= 0 && !is_instances(id) ? &unions[static_cast<std::size_t>(index[id])] : nullptr;
  }
  const InstancesCulling* find_instances(NodeId id) const {
    return id < index.size() && index[id] >= 0 && is_instances(id) ? &instances[static_cast<std::size_t>(index[id])] : nullptr;
  }
  std::size_t culled_unions() const { return unions.size(); }
  std::size_t tables() const {
    std::size_t n = 0;
    for (const auto& u : unions) n += u.tables.size();
    return n;
  }
  std::size_t culled_instances() const { return instances.size(); }
  std::vector<bool> instances_node;  // per IR node: index[] points into `instances`
  bool is_instances(NodeId id) const { return id < instances_node.size() && instances_node[id]; }
};

// Unions (and quadratic or cubic smooth unions whose k has a finite maximum) of at least
// kMinCulledChildren children, of which at least two have a box, get a hierarchy.
constexpr std::size_t kMinCulledChildren = 3;
// Hard unions put at least this many children of one shape into a table. Fewer are written out:
// llvmpipe runs a few written-out children faster than a loop over them (it executes a loop body
// for every lane while any lane is in the loop, and an `if` body whatever the lanes' conditions),
// but it compiles written-out code slowly. Measured by hand at 200x200 with table data in the
// texture (docs/benchmarks.md, section 6): the 100-object city's first frame took 3.0 s from 16 rows
// and 14.3 s from 32, its frames 1.34x as long; the 1,000-object city's 2.9 s against 12.2 s,
// frames 1.25x. From 16 a one-frame `sdfc render` and every viewer reload are 3-4x faster.
constexpr std::size_t kMinTableRows = 16;
// A child of more nodes than this (counting shared ones again) stays written out.
constexpr std::size_t kMaxTableChildNodes = 64;
// Instances of at least this many positions (a param's max_count) are culled in groups.
constexpr std::size_t kMinCulledInstances = 16;
// Without `tables`, every child is written out (how `sdfc compile --no-tables` compares them).
CullPlan plan_culling(const Module& m, bool tables = true);

// Positions per group for an array of max_count: about its square root (so a lookup costs about
// 2 sqrt(n) box tests and children), from 4 to 32.
std::size_t instance_group_size(std::size_t max_count);
// The group boxes of the first `count` positions (x, y, z triples), as the groups uniform
// (sdfc_groups_NAME, vec3[2 * group_count]) holds them: group g's lower corner at 2g, upper at 2g + 1,
// rounded outward to float and padded; groups past the count hold 1e18 (never within reach).
std::vector<float> instance_group_boxes(const float* positions, std::size_t count, std::size_t group_size,
                                        std::size_t group_count);
std::vector<float> instance_group_boxes(const double* positions, std::size_t count, std::size_t group_size,
                                        std::size_t group_count);
// Positions in a spatial order (Morton order of their cells in the positions' hull, stable): the
// order a runtime uploads moving positions in, so that the groups are compact.
std::vector<std::size_t> spatial_order(const std::vector<double>& positions);

}  // namespace sdfc
