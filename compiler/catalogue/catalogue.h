#pragma once
// The catalogue's types: what a node kind is (its fields, ranges, limits, exactness, bounds and
// Lipschitz rules, and its bodies: catalogue/kind_body.h). The table itself is assembled from the
// kind files (compiler/kinds/, one per kind or small family; kinds/table.cpp): the one table that the
// validator, the lowering, the IR printer, the docs, the JSON Schema, the evaluator, the GLSL emitter,
// the tolerance walk and the test generators read.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "catalogue/bounds.h"
#include "catalogue/kind_body.h"

namespace sdfc {

// Kind ids are stable: append new kinds, never renumber (golden files and IR dumps name them). The
// list, SDFC_NODE_KINDS(X) with X(Id, "op", number), is generated from the SDFC_KIND lines of the
// kind files (compiler/kinds/*.cpp) when CMake configures.
#include "kind_ids.h"

enum class KindId : std::uint16_t {
#define SDFC_ENUM(id, name, number) id = number,
  SDFC_NODE_KINDS(SDFC_ENUM)
#undef SDFC_ENUM
  Count = kGeneratedKindCount
};
constexpr std::size_t kKindCount = static_cast<std::size_t>(KindId::Count);

enum class Category { Primitive, Boolean, SmoothBlend, Transform, DistanceOffset, Fold, Instances, Iterate, Colour };
const char* category_name(Category c);

enum class FieldType {
  Float,      // a number or {"param": NAME} of a float param
  Vec3,       // [x, y, z] (each a number or float param), or {"param": NAME} of a vec3 param
  Count,      // a whole number, fixed at compile time (a literal or a static param)
  CountVec3,  // three whole numbers, fixed at compile time
  Axes,       // a non-empty subset of "xyz", e.g. "xz"
  Enum,       // one of `choices`
  Node,       // one child: an inline node or the name of a named node
  NodeList,   // an array of children, at least `min_children` long
  ArrayParam  // the name of a vec3_array param
};
const char* field_type_name(FieldType t);

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  // true: min itself is excluded
  // When positive: a value must be 0 or at least this (repetition periods: a tinier period has more
  // cells within |p| <= 1e4 than a float can count, and x / period overflows).
  double zero_or_at_least = 0;
  bool contains(double v) const {
    return (min_open ? v > min : v >= min) && v <= max && (v == 0 || !(std::fabs(v) < zero_or_at_least));
  }
  // Every value in [lo, hi] is allowed.
  bool contains_all(double lo, double hi) const {
    return contains(lo) && contains(hi) && !(zero_or_at_least > 0 && lo < zero_or_at_least && hi > 0);
  }
  std::string describe() const;  // "must be >= 0", "must be > 0", "any finite float"
};

// How lowering turns a field's value into the node's argument.
enum class Lowered : std::uint8_t {
  AsIs,
  Normalized,  // a direction: divided by its length (plane normals)
  // An angle in degrees becomes (sin, cos, 0) of it (the IR's sincos_degrees value op): computed once
  // per evaluation, in double at compile time when constant, instead of per point (capped_torus).
  SinCosDegrees
};

struct FieldSpec {
  std::string name;
  FieldType type;
  bool required = true;
  std::vector<double> default_value;  // used when optional and absent
  Range range;                        // per component for Float/Vec3/Count/CountVec3
  std::vector<std::string> choices;   // Enum
  std::string default_choice;         // Enum default
  std::size_t min_children = 0;       // NodeList
  std::string doc;
  Lowered lowered = Lowered::AsIs;
};

// A rule between fields that their own ranges cannot state: `field`'s largest value (its largest
// magnitude when `magnitude`) is at most the smallest component of each of `limits`, for every value
// the params involved can take (round_box: radius <= min(half_size)). The validator enforces it;
// spec/nodes.md prints NodeKind::limit_text.
struct FieldLimit {
  std::string field;
  std::vector<std::string> limits;
  bool magnitude = false;
};

// Scaled: neither a distance nor a bound (it can overestimate), but within its Lipschitz factor of
// one: value / L never overestimates, which is what the march's d / L step relies on.
enum class Exactness { Exact, Bound, ExactIfChildrenExact, Scaled };
const char* exactness_name(Exactness e);

// Where a Lipschitz factor above 1 may be divided out (passes/local_factors.cpp, spec/nodes.md,
// "Local Lipschitz factors"). Dividing a field by a positive constant keeps its zero set and sign,
// so a node whose own zero set and sign follow from its children's alone keeps its shape when a child
// is divided; a node that reads its children's values (an offset, a blend, a displacement) does not.
enum class FactorPlacement : std::uint8_t {
  Keeps,          // reads its children's values: its subtree keeps its factor and is divided above it
  PassesThrough,  // a map of the point and a positive scaling of the value (translate, stretch, a fold,
                  // colour): dividing its child is dividing it, so the division can happen below
  DividesEach     // min or max of its children (the hard booleans): each child is divided by its own
                  // factor, and the node's factor is 1
};
const char* factor_placement_name(FactorPlacement p);

struct NodeKind {
  // The members every kind states, in order (each kind file's define_kind); the rest are set after. A
  // constructor rather than aggregate initialization, so that an entry that names these alone does
  // not leave -Wmissing-field-initializers on the others.
  NodeKind(KindId kind_id, std::string op_name, Category kind_category, std::string kind_summary, std::string kind_formula,
           Exactness kind_exactness, std::string note, std::vector<FieldSpec> kind_fields)
      : id(kind_id), op(std::move(op_name)), category(kind_category), summary(std::move(kind_summary)),
        formula(std::move(kind_formula)), exactness(kind_exactness), exactness_note(std::move(note)),
        fields(std::move(kind_fields)) {}
  KindId id;
  std::string op;
  Category category;
  std::string summary;
  std::string formula;  // plain-text formula for the docs table
  Exactness exactness;
  std::string exactness_note;  // when the result stops being an exact distance
  std::vector<FieldSpec> fields;
  // When set, the node's Lipschitz bound: from its args' ranges (over every value the params can
  // take) and the largest of its children's bounds (the deformations, whose factor above 1 comes from
  // their fields); `lipschitz_doc` says the formula, for spec/nodes.md. Unset: the largest of its
  // children's (1 for leaves). passes/lipschitz.cpp composes it, tests/lipschitz_test.cpp samples it.
  double (*lipschitz_rule)(const BoundsInput& in, double children) = nullptr;
  std::string lipschitz_doc;
  // Where a child's factor above 1 is divided out (FactorPlacement); `placement_of`, when set, decides
  // per node from its attrs (instances: a hard union divides its child, a smooth one keeps it).
  FactorPlacement placement = FactorPlacement::Keeps;
  FactorPlacement (*placement_of)(const std::vector<std::int32_t>& attrs) = nullptr;
  FactorPlacement placement_for(const std::vector<std::int32_t>& attrs) const { return placement_of ? placement_of(attrs) : placement; }
  // The node's conservative box from its args and children's boxes (catalogue/bounds.h);
  // passes/bounds.cpp applies it, tests/bounds_test.cpp samples it.
  BoundsRule bounds = nullptr;
  std::string bounds_doc;  // the rule in words, for spec/nodes.md
  // When not empty: exactly one of these sets of fields is given, all of it (rotate: "axis" and
  // "angle", or "euler"). The validator enforces it and the JSON Schema states it.
  std::vector<std::vector<std::string>> forms;
  std::vector<FieldLimit> limits;
  // The node's IR args and attrs by name, in order: what lowering makes of its fields (by default
  // its number fields, in order; kinds/table.cpp fills it in) and what its bodies read by name.
  std::vector<std::string> ir_args;
  std::vector<std::string> ir_attrs;
  bool ir_args_set = false;  // the kind gave ir_args itself (lowering derives them: rotate, instances)
  // The IR args that are colours, not distances (is_colour_arg); kinds/table.cpp makes the mask.
  std::vector<std::string> colour_args;
  std::uint32_t colour_arg_mask = 0;
  // How the backends run it, and its bodies (catalogue/kind_body.h).
  CpuBody cpu;
  GlslBody glsl;
  ToleranceHook tolerance = nullptr;
  const FieldSpec* field(const std::string& name) const;
  std::string limit_text(const FieldLimit& l) const;  // "radius <= min(half_size)", "|cut_height| <= radius"
};

// The table (kinds/table.cpp), indexed by KindId.
const std::vector<NodeKind>& catalogue();
const NodeKind& kind_info(KindId id);
const NodeKind* find_kind(const std::string& op);
std::vector<std::string> kind_names();

// Smooth-blend kernels; the index is stored in the IR, so append only.
enum class Kernel : std::int32_t { Quadratic = 0, Cubic = 1, Exponential = 2 };
const std::vector<std::string>& kernel_names();

// Whether arg `i` of a shape node of kind `k` is a colour (NodeKind::colour_args: a color node's
// colour, an instances node's per-instance colours): values that do not shape the distance, which
// the distance function and the passes about distances (tolerance, physics' without_params) leave out.
inline bool is_colour_arg(KindId k, std::size_t i) { return i < 32 && (kind_info(k).colour_arg_mask >> i & 1u); }

// Below this blend radius a smooth blend is the hard operation: GLSL may flush subnormals to zero,
// and the blend divides by k.
constexpr double kSmallestBlendRadius = 1.17549435e-38;  // FLT_MIN

// Limits that keep bad input from exhausting the stack or memory; documented in spec/diagnostics.md.
constexpr std::size_t kMaxJsonDepth = 512;
constexpr std::size_t kMaxSceneNodes = 200000;
constexpr std::size_t kMaxGraphDepth = 1000;
// Node uses when each node counts once per path from the root (an `iterate` body once per copy):
// what lowering and the written-out code grow with. As many as the scene node limit, so that
// sharing cannot make a scene costlier than the largest flat one (20 levels of a node used twice,
// 40 nodes of JSON, expanded to a million uses and exhausted the memory of the compile).
constexpr std::size_t kMaxExpandedNodes = 200000;
constexpr std::size_t kMaxIterateCount = 64;
constexpr std::size_t kMaxArrayLength = 1024;
constexpr std::size_t kMaxFileBytes = 64u << 20;

}  // namespace sdfc
