#pragma once
// What a node kind's file (compiler/kinds/) gives besides its catalogue entry: its CPU body, its GLSL
// body and its tolerance hook, each written against an interface of this header, so that the kind
// sits below the layers that run it (eval/, glsl/, check/) and they read it as data.
//
// Each kind is evaluated in one of a few forms, and each backend implements every form once:
//  - Leaf: a distance from the point and the node's fields (the primitives).
//  - Map: the child's point from the node's (`to_child`, absent: the same point) and the node's
//    value from the child's (`from_child`, absent: the same value), e.g. translate, scale, round.
//  - Fold: the children combined left to right, value = combine(value, child), e.g. union.
//  - Instances: one child at many positions (the instances node; the backends' own loop and culling).
//  - Expanded: replaced by lowering before any backend sees it (iterate).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "math/colour.h"
#include "math/dual.h"
#include "math/vec.h"
#include "support/task.h"

namespace sdfc {

struct NodeKind;

enum class Form : std::uint8_t { Leaf, Map, Fold, Instances, Expanded };
const char* form_name(Form f);

// A node's fields as its kind's CPU body reads them, by name: the values the evaluator computed for
// the node's IR args (in its precision S), lifted to T. Names are the kind's IR arg and attr names
// (NodeKind::ir_args, ir_attrs); a name the kind does not have is an internal error.
template <typename T>
class Args {
 public:
  using S = typename ScalarOf<T>::type;
  Args(const NodeKind& kind, std::vector<const std::vector<S>*> values, const std::vector<std::int32_t>& attrs)
      : kind_(&kind), values_(std::move(values)), attrs_(&attrs) {}
  const std::vector<S>& values(std::string_view name) const;  // every component of the arg
  T f(std::string_view name) const { return T(values(name)[0]); }
  cpu::V3<T> v3(std::string_view name) const {
    const auto& v = values(name);
    return {T(v[0]), T(v[1]), T(v[2])};
  }
  std::int32_t attr(std::string_view name) const;

 private:
  const NodeKind* kind_;
  std::vector<const std::vector<S>*> values_;
  const std::vector<std::int32_t>* attrs_;
};

// The CPU body in one precision: batch functions over n points, filled in from a kind's per-point
// code by the adapters of kinds/kind_api.h.
template <typename T>
struct CpuHooks {
  using P = cpu::V3<T>;
  // Leaf: out[i] = the distance at p[i].
  void (*leaf)(const Args<T>&, const P* p, std::size_t n, T* out) = nullptr;
  // Map: q[i] = the child's point for p[i]; carry[i] what from_child needs of that mapping.
  void (*to_child)(const Args<T>&, const P* p, std::size_t n, P* q, T* carry) = nullptr;
  // Map: out[i] (the child's value on entry) = the node's value at p[i].
  void (*from_child)(const Args<T>&, const P* p, std::size_t n, const T* carry, T* out) = nullptr;
  // Fold: out[at[j]] = combine(out[at[j]], d[j]) for j < n (at null: at[j] = j).
  void (*combine)(const Args<T>&, std::size_t n, const std::uint32_t* at, const T* d, T* out) = nullptr;
};

// The CPU body in every precision the evaluator runs in.
struct CpuBody {
  Form form = Form::Expanded;
  CpuHooks<float> f32;
  CpuHooks<double> f64;
  CpuHooks<Dual<float>> dual32;
  CpuHooks<Dual<double>> dual64;
  CpuHooks<Coloured<float>> colour32;
  CpuHooks<Coloured<double>> colour64;
  template <typename T> const CpuHooks<T>& hooks() const;
  // Whether the form's hooks are all there (the catalogue test checks every kind).
  bool complete() const;
};

// The source of a GLSL helper function and the helpers it calls (which come first in the output).
struct HelperSource {
  std::string name;
  std::vector<std::string> deps;
  std::string code;
};

// What a kind's GLSL body writes through, for one node (glsl/ implements it over its writer).
class KindEmitter {
 public:
  virtual ~KindEmitter() = default;
  virtual std::string arg(std::string_view name) = 0;  // an expression for an IR arg
  // The arg is a constant of exactly these components (and no union table overrides it).
  virtual bool arg_is(std::string_view name, const std::vector<double>& components) = 0;
  virtual std::int32_t attr(std::string_view name) = 0;
  virtual std::size_t child_count() = 0;
  // The child's distance variable at point p; its colour is colour() after.
  virtual Task<std::string> child(std::size_t i, std::string p) = 0;
  virtual std::string call(const std::string& helper, const std::string& p) = 0;  // helper(p, every arg)
  virtual std::string point(const std::string& expr) = 0;  // declares a vec3 temporary
  virtual std::string dist(const std::string& expr) = 0;   // declares a float temporary
  virtual std::string fresh(const std::string& prefix) = 0;
  virtual void statement(const std::string& text) = 0;
  virtual void use_helper(const std::string& name) = 0;
  virtual bool has_precise() = 0;  // the target has `precise` (GLSL 4.00 and up)
  // The colour function (spec/nodes.md, "Colour"): off, colours are not written.
  virtual bool colour_mode() = 0;
  virtual std::string colour() = 0;  // of the child reached last
  virtual void set_colour(std::string expr) = 0;
  virtual std::string colour_var(const std::string& expr) = 0;  // declares a vec3 temporary
  // A union or smooth union the culling plan covers: its culled code, written by glsl/.
  virtual bool culled() = 0;
  virtual Task<std::string> culled_fold(std::string p) = 0;
};
using GlslEmit = Task<std::string> (*)(KindEmitter& w, std::string p);

struct GlslBody {
  std::vector<HelperSource> helpers;  // this kind's helpers, in output order
  std::string call;                   // Leaf: the helper called as call(p, every arg), when no emit
  GlslEmit emit = nullptr;            // the node's code; co_returns its distance variable
};

// The tolerance walk's view of one node (check/tolerance.cpp, spec/tolerance.md): the hook sets what
// the node does to the float error of the point its children see and to its own rounding; the walk
// fills in the inputs and the defaults first.
struct ToleranceSite {
  using V3d = cpu::V3<double>;
  static constexpr double kUlp = 0x1p-23;  // ulp(1) in float
  static double max_abs(const V3d& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }
  const Args<double>* args = nullptr;
  V3d q;              // the point, in double
  double mq = 0;      // max |q_i|
  double c = 0;       // the node's largest value over the check's region
  double m = 0;       // M(X, q): the magnitude its rounding is taken against (default 1 + mq + c)
  double sens = 2.0;  // how its value moves with its args' error
  double moved_scale = 1.0;  // the children's point is q / s below a scale
  double extra = 0.0;        // the node's own rounding beyond 8 ulp of its magnitude (displace)
  bool maps_point = true;    // false: the children see the node's point as it is
  bool collapses = false;    // the map sends a neighbourhood of q onto fewer dimensions (a pull)
  V3d period{0.0, 0.0, 0.0};  // a fold's periods per axis and how far its borders reach
  V3d span{INFINITY, INFINITY, INFINITY};
  V3d to_locus{INFINITY, INFINITY, INFINITY};  // per axis, how far q is from a fold's plane or cell border
  std::uint8_t child_orient = 0;  // how the children's point turns against p (bits: mirrored axes, 8: turned)
  struct Branch {
    std::size_t child;
    V3d to;
    double factor, extra;
  };
  std::vector<Branch> branches;  // each child (or each copy of it) and its point
  void branch(std::size_t child, const V3d& to, double factor = 1.0, double branch_extra = 0.0) {
    branches.push_back({child, to, factor, branch_extra});
  }
};
using ToleranceHook = void (*)(ToleranceSite& s, std::size_t child_count);

// The hook of a node that hands its point on as it is (booleans, blends, offsets, colour) or has
// no children (most primitives): each child at q, nothing of its own beyond its rounding.
void tolerance_keeps_point(ToleranceSite& s, std::size_t child_count);

}  // namespace sdfc
