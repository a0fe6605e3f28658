#include "check/tolerance.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <thread>

#include "eval/eval.h"
#include "ir/value_math.h"
#include "passes/pass.h"

namespace sdfc {

namespace {

constexpr double kUlp = 0x1p-23;  // ulp(1) in float

using V3d = cpu::V3<double>;

double max_abs(const V3d& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

}  // namespace

// What the walk needs of each node, computed once per module.
struct PathBudget {
  Module module;
  std::vector<std::vector<double>> values;  // value nodes, in double, params at their defaults
  // Per shape node: C (the largest magnitude among its values), E (the largest error of a value as
  // the float evaluator computes it) and the rotations computed among its values.
  std::vector<double> largest, error;
  std::vector<std::size_t> rotations;
  // Per shape node: max(1, its Lipschitz bound). A node's rounding of its point (and of its values)
  // reaches its result through its field, which may stretch it by that much (a stretch by 1e6 under
  // a repeat: the repeat's float cell coordinate, 5e-4 off at 4300, moved the value by 226; found by
  // the random graphs).
  std::vector<double> lipschitz;
};

namespace {

// The float values of every value node, as Evaluator<float> computes them (eval/eval.cpp), next to
// the double ones: their differences are the rounding the float evaluator starts from.
void value_errors(const Module& m, const std::vector<std::vector<double>>& values, std::vector<double>& err,
                  std::vector<std::size_t>& rot) {
  std::vector<std::vector<float>> f(m.size());
  err.assign(m.size(), 0.0);
  rot.assign(m.size(), 0);
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (n.is_shape) continue;
    switch (n.value_op()) {
      case ValueOp::Const:
        for (double d : n.data) f[id].push_back(static_cast<float>(d));
        break;
      case ValueOp::Uniform:
        for (double d : m.params[static_cast<std::size_t>(n.attrs[attr::kParam])].default_value)
          f[id].push_back(static_cast<float>(d));
        break;
      default: {
        std::vector<const std::vector<float>*> operands;
        for (NodeId a : n.args) {
          operands.push_back(&f[a]);
          rot[id] += rot[a];
        }
        f[id] = apply_value_op<float>(n.value_op(), operands);
        if (n.value_op() == ValueOp::RotAxisAngle) rot[id] += 1;
        if (n.value_op() == ValueOp::RotEuler) rot[id] += 3;
        if (n.value_op() == ValueOp::SinCosDegrees) rot[id] += 1;  // the GPU's sin and cos, as a rotation's
      }
    }
    for (std::size_t i = 0; i < f[id].size() && i < values[id].size(); ++i)
      err[id] = std::max(err[id], std::fabs(static_cast<double>(f[id][i]) - values[id][i]));
  }
}

// The walk at one point: an explicit stack (graphs may be as deep as the format allows), and a memo
// of each node's result at the last point it was reached with (shared nodes reached again with the
// same point, as the evaluator memoizes them).
class Walker {
 public:
  explicit Walker(const PathBudget& b) : b_(b), memo_(b.module.size()) {}

  // Cell borders within rounding of the point, by how the path to them turned the point: per axis
  // a, bit 2a (the path keeps the axis's direction) and bit 2a + 1 (a mirror reversed it); bit 6:
  // a path that turned the point (rotate, twist, bend), so that no axis is known. `site` names, per
  // bit, the fold (node and point) whose float `mod` decided that border: one evaluation decides it
  // once wherever the same node is reached with the same point, as the evaluator memoizes it.
  struct Borders {
    std::uint8_t bits = 0;
    std::array<std::uint64_t, 7> site{};
    bool independent = false;  // two folds decided borders in one direction, each on its own

    // Each fold's float `mod` lands on its own side of its border, while a neighbour p + delta
    // moves every branch's point alike: one delta reproduces any mix of sides only where no two
    // folds decide borders in the same direction, or where any of them passed a turn (the eval
    // fuzzer: a repeat under 59 instances, whose copies meet their own cell borders in z at once).
    void merge(const Borders& o) {
      for (int i = 0; i < 7; ++i) {
        if (!o.site[i]) continue;
        if (site[i] && site[i] != o.site[i]) independent = true;
        if (!site[i]) site[i] = o.site[i];
      }
      auto turned_clash = [](const Borders& t, const Borders& u) {
        if (!t.site[6]) return false;
        for (int i = 0; i < 7; ++i)
          if (u.site[i] && u.site[i] != t.site[6]) return true;
        return false;
      };
      independent = independent || o.independent || turned_clash(*this, o) || turned_clash(o, *this);
      bits |= o.bits;
    }
    // Borders met on paths that see the point move in opposite (or unknown) directions: each
    // branch's float `mod` may land on either side of its border on its own, and a neighbour
    // p + delta moves the branches' points apart, so no neighbour shows what float computed (random
    // graphs: a repeat intersected with its own y mirror, on a border 1.5 periods out).
    bool unresolvable() const {
      for (int a = 0; a < 3; ++a)
        if ((bits >> (2 * a) & 3) == 3) return true;
      return independent || ((bits & 64) && (bits & 63));
    }
  };

  struct Result {
    double w, magnitude;
    bool unresolved;  // a repetition on a walked path cannot place the point in its cell in float
    Borders borders;
  };

  // `rounding`: how far the float point is from p before the evaluation starts.
  Result run(const glm::dvec3& p, double rounding) {
    ++epoch_;
    branches_.clear();
    frames_.clear();
    enter(b_.module.root, V3d(p.x, p.y, p.z), rounding, false, 0);
    Result last{0, 0, false, {}};
    while (!frames_.empty()) {
      Frame& f = frames_.back();
      if (f.next < f.end) {
        const Branch br = branches_[f.next];
        const Memo& m = memo_[br.child];
        if (m.epoch == epoch_ && m.q.x == br.q.x && m.q.y == br.q.y && m.q.z == br.q.z && m.moved == br.moved &&
            m.after_fold == br.after_fold && m.orient == br.orient) {
          fold(f, br, {m.w, m.magnitude, m.unresolved, m.borders});
          continue;
        }
        enter(br.child, br.q, br.moved, br.after_fold, br.orient);
        continue;
      }
      Result r{f.own + f.best, f.magnitude, f.unresolved, f.borders};
      Memo& m = memo_[f.id];
      m = {epoch_, f.q, f.moved, f.after_fold, f.orient, r.w, r.magnitude, r.unresolved, r.borders};
      branches_.resize(f.begin);
      frames_.pop_back();
      if (frames_.empty()) {
        last = r;
        break;
      }
      Frame& parent = frames_.back();
      fold(parent, branches_[parent.next], r);
    }
    if (last.borders.unresolvable()) last.unresolved = true;
    return last;
  }

 private:
  struct Branch {
    NodeId child;
    V3d q;
    double moved;  // how far float rounding may have moved q (in q's units)
    bool after_fold;  // a fold above had q within `moved` of its plane or a cell border
    double factor, extra;
    std::uint8_t orient = 0;  // bits 0-2: the axes a mirror above reversed; bit 3: a turn above
  };
  struct Frame {
    NodeId id;
    V3d q;
    double moved;
    bool after_fold;
    std::uint8_t orient;
    double own, best, magnitude;
    bool unresolved;
    Borders borders;
    std::size_t begin, end, next;
  };
  struct Memo {
    std::uint64_t epoch = 0;
    V3d q;
    double moved = 0;
    bool after_fold = false;
    std::uint8_t orient = 0;
    double w = 0, magnitude = 0;
    bool unresolved = false;
    Borders borders;
  };

  const PathBudget& b_;
  std::vector<Memo> memo_;
  std::vector<Branch> branches_;
  std::vector<Frame> frames_;
  std::uint64_t epoch_ = 0;

  static void fold(Frame& f, const Branch& br, Result r) {
    f.best = std::max(f.best, br.extra + br.factor * r.w);
    f.magnitude = std::max(f.magnitude, br.factor * r.magnitude);
    f.unresolved = f.unresolved || r.unresolved;
    f.borders.merge(r.borders);
    ++f.next;
  }

  const std::vector<double>& val(NodeId v) const { return b_.values[v]; }
  V3d v3(NodeId v) const { return {val(v)[0], val(v)[1], val(v)[2]}; }

  // A fold's node, point and orientation as one nonzero key: equal keys are one float evaluation.
  static std::uint64_t fold_site(NodeId id, const V3d& q, std::uint8_t orient) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull ^ (static_cast<std::uint64_t>(id) << 8 | orient);
    for (double x : {q.x, q.y, q.z}) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = (h ^ bits) * 0x100000001b3ull;
      h ^= h >> 29;
    }
    return h | 1;
  }

  // A fold cannot place a point in its cell when the point's float error `moved` reaches half its
  // period c along an axis that has cell borders there: any phase in the cell, on either side of a
  // border, is then a float answer, and a child that jumps at its own borders (a repeat of a
  // repeat) can take any of its values (the eval fuzzer: period 0.001 at |y| = 4550, where float's
  // spacing is 0.0005). `span`: how far from 0 the borders reach (infinite for `repeat`).
  static bool unresolvable(double x, double c, double moved, double span) {
    return c > 0.0 && moved >= 0.5 * c && std::fabs(x) - moved < span;
  }

  void enter(NodeId id, const V3d& q, double moved, bool after_fold, std::uint8_t orient) {
    const Node& n = b_.module.node(id);
    const double mq = max_abs(q);
    const double c = b_.largest[id], e = b_.error[id];
    // The node's kind says what it does to the point and to its own rounding (its tolerance hook,
    // in its kind file); the site starts from the defaults of a node that hands its point on.
    const NodeKind& kind = kind_info(n.kind());
    std::vector<const std::vector<double>*> arg_values;
    for (NodeId a : n.args) arg_values.push_back(&val(a));
    const Args<double> args(kind, std::move(arg_values), n.attrs);
    ToleranceSite s;
    s.args = &args;
    s.q = q;
    s.mq = mq;
    s.c = c;
    s.m = 1.0 + mq + c;  // M(X, q)
    s.child_orient = orient;
    if (!kind.tolerance) throw InternalError(kind.op + " has no tolerance hook");
    kind.tolerance(s, n.kids.size());
    const double m = s.m, sens = s.sens, moved_scale = s.moved_scale, extra = s.extra;
    const bool maps_point = s.maps_point, collapses = s.collapses;
    const V3d period = s.period, span = s.span, to_locus = s.to_locus;
    const std::uint8_t child_orient = s.child_orient;
    std::size_t begin = branches_.size();
    for (const auto& br : s.branches) branches_.push_back({n.kids[br.child], br.to, 0.0, false, br.factor, br.extra});
    const double rounding = 8.0 * kUlp * m + sens * e + std::ldexp(1.0, -11) * static_cast<double>(b_.rotations[id]) * (1.0 + mq);
    const double own = b_.lipschitz[id] * rounding + extra;
    // A node that maps the point moves its children's point by at most its own rounding (the
    // mappings have Lipschitz factor 1), divided by |s| below a scale.
    const double moved_here = maps_point ? moved + rounding : moved;
    bool unresolved = false, near_locus = false, near_border = false;
    for (int a = 0; a < 3; ++a) {
      unresolved = unresolved || unresolvable(q[a], period[a], moved_here, span[a]);
      near_locus = near_locus || collapses || to_locus[a] <= moved_here;
      near_border = near_border || (period[a] > 0.0 && to_locus[a] <= moved_here);
    }
    // A cell border within rounding of a point that an earlier fold had on its plane or border: the
    // float point may be on either side of it, but every point near p maps to one side (the earlier
    // fold folds both sides of its locus together), so no neighbour of p shows the other side's
    // value (the eval fuzzer: a repeat of period 0.001 on its border, a mirror, another repeat).
    if (after_fold && near_border) unresolved = true;
    Borders borders;
    const std::uint64_t site = fold_site(id, q, orient);
    for (int a = 0; a < 3; ++a)
      if (period[a] > 0.0 && to_locus[a] <= moved_here) {
        const int bit = orient & 8 ? 6 : 2 * a + (orient >> a & 1);
        borders.bits |= static_cast<std::uint8_t>(1 << bit);
        borders.site[static_cast<std::size_t>(bit)] = site;
      }
    for (std::size_t i = begin; i < branches_.size(); ++i) {
      branches_[i].moved = moved_here * moved_scale;
      branches_[i].after_fold = after_fold || near_locus;
      branches_[i].orient = child_orient;
    }
    frames_.push_back({id, q, moved, after_fold, orient, own, 0.0, m, unresolved, borders, begin, branches_.size(), begin});
  }
};

}  // namespace

glm::dvec3 float_point(const glm::dvec3& p) {
  glm::dvec3 out;
  for (int a = 0; a < 3; ++a) {
    volatile float f = static_cast<float>(p[a]);  // a store and a load the vectorizer keeps
    out[a] = static_cast<double>(f);
  }
  return out;
}

double TolerancePolicy::budget(const glm::dvec3& p, double reference) const {
  return budgets({p}, {reference}, 1)[0];
}

bool TolerancePolicy::resolvable(const glm::dvec3& p) const {
  std::vector<char> unresolved;
  budgets({p}, {0.0}, 1, &unresolved);
  return !unresolved[0];
}

std::vector<double> TolerancePolicy::budgets(const std::vector<glm::dvec3>& points, const std::vector<double>& reference,
                                             unsigned threads, std::vector<char>* unresolved) const {
  std::vector<double> out(points.size());
  if (unresolved) unresolved->assign(points.size(), 0);
  const double root_lipschitz = paths->lipschitz[paths->module.root];  // max(1, L)
  auto work = [&](std::size_t begin, std::size_t end) {
    Walker w(*paths);
    for (std::size_t i = begin; i < end; ++i) {
      const glm::dvec3& p = points[i];
      double ref = i < reference.size() && std::isfinite(reference[i]) ? std::fabs(reference[i]) : 0.0;
      // The reference reads p, a float evaluation float(p): their fields differ there by at most
      // the field's Lipschitz bound times the distance between the two (0 for the check's points).
      const glm::dvec3 f = float_point(p);
      double rounding = std::max({std::fabs(f.x - p.x), std::fabs(f.y - p.y), std::fabs(f.z - p.z)});
      Walker::Result r = w.run(p, rounding);
      out[i] = 32.0 * kUlp * (1.0 + ref) + root_lipschitz * glm::length(f - p) + r.w;
      if (unresolved) (*unresolved)[i] = r.unresolved;
    }
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  if (threads == 1 || points.size() < 2048) {
    work(0, points.size());
    return out;
  }
  std::size_t per = (points.size() + threads - 1) / threads;
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    std::size_t begin = t * per, end = std::min(points.size(), begin + per);
    if (begin >= end) break;
    pool.emplace_back(work, begin, end);
  }
  for (auto& th : pool) th.join();
  return out;
}

double TolerancePolicy::magnitude(const glm::dvec3& p) const {
  Walker w(*paths);
  return w.run(p, 0.0).magnitude;
}

TolerancePolicy tolerance_policy(const Module& m) {
  TolerancePolicy t;
  auto b = std::make_shared<PathBudget>();
  b->module = m;
  b->values = value_defaults(m);
  std::vector<double> value_error;
  std::vector<std::size_t> value_rotations;
  value_errors(m, b->values, value_error, value_rotations);
  b->lipschitz = lipschitz_bounds(m);
  for (double& l : b->lipschitz) l = std::max(1.0, l);
  b->largest.assign(m.size(), 0.0);
  b->error.assign(m.size(), 0.0);
  b->rotations.assign(m.size(), 0);
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (!n.is_shape) continue;
    for (std::size_t i = 0; i < n.args.size(); ++i) {
      NodeId a = n.args[i];
      if (is_colour_arg(n.kind(), i)) continue;  // colours shape no distance
      b->error[id] = std::max(b->error[id], value_error[a]);
      b->rotations[id] += value_rotations[a];
      // A translate's offset and an instance's positions count through the points they make.
      bool offset = (n.kind() == KindId::Translate || n.kind() == KindId::Instances) && i == 0;
      if (!offset)
        for (double d : b->values[a]) b->largest[id] = std::max(b->largest[id], std::fabs(d));
    }
  }

  // S, as reported (and as the check points size their box): scale nodes multiply what lies beneath
  // them, s * f(p / s), so each constant counts at its magnitude times the product of the scale
  // factors above it (the largest over all paths). Found by random scenes: scale(1e6) of a union
  // holding another scale(1e6) makes distances of 1e12.
  std::vector<double> above(m.size(), 0.0);  // product of scale factors on the way down (0: unreached)
  above[m.root] = 1.0;
  for (NodeId id = static_cast<NodeId>(m.size()); id-- > 0;) {  // parents come after their children
    const Node& n = m.node(id);
    if (!n.is_shape || above[id] == 0.0) continue;
    double factor = 1.0;
    if (n.kind() == KindId::Scale || n.kind() == KindId::Stretch)
      for (double s : b->values[n.args[0]]) factor = std::max(factor, std::fabs(s));
    for (NodeId a : n.args)
      for (double d : b->values[a]) t.scene_scale = std::max(t.scene_scale, above[id] * std::fabs(d));
    for (NodeId k : n.kids) above[k] = std::max(above[k], above[id] * factor);
  }
  std::vector<std::size_t> path(m.size(), 0);
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (n.is_shape) {
      std::size_t longest = 0;
      for (NodeId k : n.kids) longest = std::max(longest, path[k]);
      path[id] = longest + 1;
    } else if (n.value_op() == ValueOp::RotAxisAngle || n.value_op() == ValueOp::RotEuler ||
               n.value_op() == ValueOp::SinCosDegrees) {
      t.uniform_rotations += n.value_op() == ValueOp::RotEuler ? 3 : 1;
    }
  }
  t.path_length = path[m.root];
  t.paths = std::move(b);
  return t;
}

}  // namespace sdfc
