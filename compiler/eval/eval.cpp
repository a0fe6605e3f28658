#include "eval/eval.h"

#include <algorithm>
#include <thread>

#include "ir/value_math.h"
#include "kinds/common.h"
#include "support/diagnostics.h"

namespace sdfc {

// Its own plan without tables: one hierarchy over all of a union's children culls best here. A hard
// union's value does not depend on the hierarchy (a skipped child is farther than the minimum), so
// the values are the shader's either way.
template <typename T>
Evaluator<T>::Evaluator(const Module& m, const std::vector<std::vector<double>>& overrides, bool cull)
    : Evaluator(m, cull ? plan_culling(m, false) : CullPlan{}, overrides) {}

// A table's hierarchy is groups of the plan like any other (passes/culling.h), walked depth first,
// left before right, with the same test: what glsl/union_tables.cpp writes as a loop over the
// flattened boxes, the culled walk below visits, evaluating each row's own child.
template <typename T>
Evaluator<T>::Evaluator(const Module& m, const CullPlan& cull_plan, const std::vector<std::vector<double>>& overrides)
    : module_(m), values_(m.size()), users_(m.size(), 0), cull_(cull_plan) {
  if (!cull_.index.empty() && cull_.index.size() != m.size())
    throw InternalError("the evaluator was given the culling plan of another module");
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    for (NodeId k : n.kids) ++users_[k];
    if (n.is_shape) continue;
    switch (n.value_op()) {
      case ValueOp::Const:
        for (double d : n.data) values_[id].push_back(static_cast<S>(d));
        break;
      case ValueOp::Uniform: {
        auto param = static_cast<std::size_t>(n.attrs[attr::kParam]);
        const auto& v = param < overrides.size() && !overrides[param].empty() ? overrides[param] : m.params[param].default_value;
        for (double d : v) values_[id].push_back(static_cast<S>(d));
        break;
      }
      default: {
        std::vector<const std::vector<S>*> operands;
        for (NodeId a : n.args) operands.push_back(&values_[a]);
        values_[id] = apply_value_op<S>(n.value_op(), operands);
      }
    }
  }
  users_[m.root] += 1;
  // Culled instances: the group boxes of the positions this evaluator sees, as the runtime uploads
  // them for the shader (instance_group_boxes).
  for (NodeId id = 0; id < m.size(); ++id)
    if (const InstancesCulling* plan = cull_.find_instances(id)) {
      std::vector<double> pos(values_[m.node(id).args[0]].begin(), values_[m.node(id).args[0]].end());
      instance_groups_[id] = instance_group_boxes(pos.data(), pos.size() / 3, plan->group_size, plan->group_count);
    }
}

template <typename T>
std::vector<typename Evaluator<T>::S> Evaluator<T>::instance_colours(const Node& n) const {
  if (n.args.size() < 3) return {};
  // Copy i takes colour i mod their count (a palette repeats), as the shader indexes them; no
  // colours at all (a uniform array set to none) read as the shader's unset entry 0, black.
  const std::vector<S>& given = values_[n.args[2]];
  std::vector<S> c(values_[n.args[0]].size(), S(0));
  if (!given.empty())
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = given[i % given.size()];
  return c;
}

template <typename T>
T Evaluator<T>::distance(const vec3& p) const {
  T out;
  distances(&p, 1, &out);
  return out;
}

template <typename T>
void Evaluator<T>::distances(const vec3* points, std::size_t n, T* out) const {
  for (std::size_t start = 0; start < n; start += kBatch) {
    std::size_t count = std::min(kBatch, n - start);
    Run run;
    Points pts{0, std::vector<vec3>(points + start, points + start + count)};
    run_task(shape(run, module_.root, pts, out + start));
  }
}

template <typename T>
void Evaluator<T>::distances_parallel(const vec3* points, std::size_t n, T* out, unsigned threads) const {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::size_t per = (n + threads - 1) / threads;
  if (threads == 1 || n < 2 * kBatch) return distances(points, n, out);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) {
    std::size_t begin = t * per, end = std::min(n, begin + per);
    if (begin >= end) break;
    pool.emplace_back([=, this] { distances(points + begin, end - begin, out + begin); });
  }
  for (auto& th : pool) th.join();
}

template <typename T>
Task<> Evaluator<T>::shape(Run& run, NodeId id, const Points& pts, T* out) const {
  if (users_[id] <= 1) return compute(run, id, pts, out);
  return shared(run, id, pts, out);
}

template <typename T>
Task<> Evaluator<T>::shared(Run& run, NodeId id, const Points& pts, T* out) const {
  auto key = std::make_pair(id, pts.id);
  auto it = run.memo.find(key);
  if (it == run.memo.end()) {
    std::vector<T> result(pts.p.size());
    co_await compute(run, id, pts, result.data());
    it = run.memo.emplace(key, std::move(result)).first;
  }
  std::copy(it->second.begin(), it->second.end(), out);
}

template <typename T>
Args<T> Evaluator<T>::args_of(const Node& n) const {
  std::vector<const std::vector<S>*> values;
  values.reserve(n.args.size());
  for (NodeId a : n.args) values.push_back(&values_[a]);
  return Args<T>(kind_info(n.kind()), std::move(values), n.attrs);
}

// Each form of kind (catalogue/kind_body.h) is walked here once; the kind's own code is its hooks.
template <typename T>
Task<> Evaluator<T>::compute(Run& run, NodeId id, const Points& pts, T* out) const {
  const Node& n = module_.node(id);
  const NodeKind& kind = kind_info(n.kind());
  const CpuHooks<T>& hooks = kind.cpu.hooks<T>();
  const std::size_t count = pts.p.size();
  switch (kind.cpu.form) {
    case Form::Leaf:
      hooks.leaf(args_of(n), pts.p.data(), count, out);
      co_return;
    case Form::Map: {
      const Args<T> args = args_of(n);
      std::vector<T> carry;
      if (!hooks.to_child) {
        co_await shape(run, n.kids[0], pts, out);
      } else {
        if (hooks.from_child) carry.resize(count);
        Points q = derive(run, count);
        hooks.to_child(args, pts.p.data(), count, q.p.data(), carry.data());
        co_await shape(run, n.kids[0], q, out);
      }
      if (hooks.from_child) hooks.from_child(args, pts.p.data(), count, carry.data(), out);
      co_return;
    }
    case Form::Fold: {
      if (const UnionCulling* plan = cull_.find(id)) {
        co_await culled_union(run, n, *plan, pts, out);
        co_return;
      }
      const Args<T> args = args_of(n);
      co_await shape(run, n.kids[0], pts, out);
      std::vector<T> di(count);
      for (std::size_t c = 1; c < n.kids.size(); ++c) {
        co_await shape(run, n.kids[c], pts, di.data());
        hooks.combine(args, count, nullptr, di.data(), out);
      }
      co_return;
    }
    case Form::Instances:
      co_await instances(run, id, n, pts, out);
      co_return;
    case Form::Expanded: break;
  }
  throw InternalError("the evaluator reached " + kind.op + ", which lowering expands");
}

// One child at every position: the first seeds the result, the rest are combined into it in order,
// as the GLSL writes it.
template <typename T>
Task<> Evaluator<T>::instances(Run& run, NodeId id, const Node& n, const Points& pts, T* out) const {
  if (const InstancesCulling* plan = cull_.find_instances(id)) {
    co_await culled_instances(run, n, *plan, instance_groups_.at(id), pts, out);
    co_return;
  }
  const std::size_t count = pts.p.size();
  const auto& p = pts.p;
  const auto& pos = values_[n.args[0]];
  T k = T(f1(n.args[1]));
  bool smooth = n.attrs[attr::kCombine] == 1;
  int kernel = n.attrs[attr::kInstancesKernel];
  const auto colours = instance_colours(n);
  std::fill(out, out + count, T(static_cast<S>(kFarDistance)));
  std::vector<T> di(count);
  for (std::size_t j = 0; j + 2 < pos.size(); j += 3) {
    vec3 o{T(pos[j]), T(pos[j + 1]), T(pos[j + 2])};  // braces: clang reads the parenthesized form as a function declaration
    Points q = derive(run, count);
    for (std::size_t i = 0; i < count; ++i) q.p[i] = p[i] - o;
    T* copy = j == 0 ? out : di.data();
    co_await shape(run, n.kids[0], q, copy);
    if (!colours.empty())
      for (std::size_t i = 0; i < count; ++i) cpu::paint(copy[i], colours.data() + j);
    if (j == 0) continue;
    for (std::size_t i = 0; i < count; ++i) out[i] = smooth ? cpu::smin(kernel, out[i], di[i], k) : cpu::min_(out[i], di[i]);
  }
}

// The culled union, as glsl/shape_glsl.cpp writes it: the first child in the plan's order seeds the
// value, then each group of the hierarchy is tested, in order, against the value so far, for the
// points still in it; a leaf's children are evaluated at its points and folded in.
template <typename T>
Task<> Evaluator<T>::culled_union(Run& run, const Node& n, const UnionCulling& plan, const Points& pts, T* out) const {
  const std::size_t count = pts.p.size();
  co_await shape(run, n.kids[plan.order[0]], pts, out);
  const Args<T> args = args_of(n);
  const auto combine = kind_info(n.kind()).cpu.hooks<T>().combine;
  const T reach = T(static_cast<S>(plan.reach));
  std::vector<std::uint32_t> all(count);
  for (std::size_t i = 0; i < count; ++i) all[i] = static_cast<std::uint32_t>(i);
  std::vector<T> di;
  // Explicit stack of (group, points): each hierarchy is visited depth first, left before right,
  // the hierarchies in turn.
  struct Visit {
    std::int32_t group;
    std::vector<std::uint32_t> points;
  };
  std::vector<Visit> pending;
  for (auto root = plan.roots.rbegin(); root != plan.roots.rend(); ++root) pending.push_back({*root, all});
  while (!pending.empty()) {
    Visit v = std::move(pending.back());
    pending.pop_back();
    const CullGroup& g = plan.groups[static_cast<std::size_t>(v.group)];
    if (!g.box.always) {
      const vec3 lo(T(static_cast<S>(g.box.lo[0])), T(static_cast<S>(g.box.lo[1])), T(static_cast<S>(g.box.lo[2])));
      const vec3 hi(T(static_cast<S>(g.box.hi[0])), T(static_cast<S>(g.box.hi[1])), T(static_cast<S>(g.box.hi[2])));
      const T growth = T(static_cast<S>(g.box.growth));
      std::size_t kept = 0;
      for (std::uint32_t i : v.points)
        if (cpu::cull_visits(pts.p[i], lo, hi, growth, out[i], reach)) v.points[kept++] = i;
      v.points.resize(kept);
    }
    if (v.points.empty()) continue;
    if (g.left >= 0) {
      // Right is pushed first so that left is visited first, with the value its own children leave.
      pending.push_back({g.right, v.points});
      pending.push_back({g.left, std::move(v.points)});
      continue;
    }
    const bool whole = v.points.size() == count;
    Points sub = whole ? Points{} : derive(run, v.points.size());
    if (!whole)
      for (std::size_t j = 0; j < v.points.size(); ++j) sub.p[j] = pts.p[v.points[j]];
    di.resize(v.points.size());
    for (std::uint32_t c = g.begin; c < g.end; ++c) {
      co_await shape(run, n.kids[plan.order[c]], whole ? pts : sub, di.data());
      combine(args, v.points.size(), v.points.data(), di.data(), out);
    }
  }
}

// Culled instances, as glsl/shape_glsl.cpp writes them: the first position seeds the value; each
// group of consecutive positions is tested, in order, against the value so far, and its positions
// are folded in at the points within reach.
template <typename T>
Task<> Evaluator<T>::culled_instances(Run& run, const Node& n, const InstancesCulling& plan, const std::vector<float>& groups,
                                      const Points& pts, T* out) const {
  const std::size_t count = pts.p.size();
  const auto& pos = values_[n.args[0]];
  const std::size_t active = pos.size() / 3;
  std::fill(out, out + count, T(static_cast<S>(kFarDistance)));
  if (active == 0) co_return;
  const bool smooth = n.attrs[attr::kCombine] == 1;
  const T k = T(f1(n.args[1]));
  const int kernel = n.attrs[attr::kInstancesKernel];
  auto at = [&](std::size_t j) { return vec3(T(pos[3 * j]), T(pos[3 * j + 1]), T(pos[3 * j + 2])); };
  const auto colours = instance_colours(n);
  {
    vec3 o = at(0);
    Points q = derive(run, count);
    for (std::size_t i = 0; i < count; ++i) q.p[i] = pts.p[i] - o;
    co_await shape(run, n.kids[0], q, out);
    if (!colours.empty())
      for (std::size_t i = 0; i < count; ++i) cpu::paint(out[i], colours.data());
  }
  auto lift = [](float v) { return T(static_cast<S>(v)); };
  const vec3 clo(lift(plan.child.lo[0]), lift(plan.child.lo[1]), lift(plan.child.lo[2]));
  const vec3 chi(lift(plan.child.hi[0]), lift(plan.child.hi[1]), lift(plan.child.hi[2]));
  const T growth = lift(plan.child.growth), reach = lift(plan.reach);
  std::vector<std::uint32_t> near;
  std::vector<T> di;
  for (std::size_t g = 0; g < plan.group_count; ++g) {
    std::size_t first = g * plan.group_size;
    if (first >= active) break;
    const float* b = &groups[6 * g];
    // As the shader: the group's position box plus the child's box, added in float.
    const vec3 lo = vec3(lift(b[0]), lift(b[1]), lift(b[2])) + clo;
    const vec3 hi = vec3(lift(b[3]), lift(b[4]), lift(b[5])) + chi;
    near.clear();
    for (std::size_t i = 0; i < count; ++i)
      if (cpu::cull_visits(pts.p[i], lo, hi, growth, out[i], reach)) near.push_back(static_cast<std::uint32_t>(i));
    if (near.empty()) continue;
    di.resize(near.size());
    for (std::size_t j = std::max<std::size_t>(first, 1); j < std::min(first + plan.group_size, active); ++j) {
      vec3 o = at(j);
      Points q = derive(run, near.size());
      for (std::size_t i = 0; i < near.size(); ++i) q.p[i] = pts.p[near[i]] - o;
      co_await shape(run, n.kids[0], q, di.data());
      if (!colours.empty())
        for (std::size_t i = 0; i < near.size(); ++i) cpu::paint(di[i], colours.data() + 3 * j);
      for (std::size_t i = 0; i < near.size(); ++i) {
        T& d = out[near[i]];
        d = smooth ? cpu::smin(kernel, d, di[i], k) : cpu::min_(d, di[i]);
      }
    }
  }
}

template class Evaluator<float>;
template class Evaluator<double>;
template class Evaluator<Dual<double>>;
template class Evaluator<Dual<float>>;
template class Evaluator<Coloured<float>>;
template class Evaluator<Coloured<double>>;

template <typename S>
std::vector<ColourSample> colours_at(const Evaluator<Coloured<S>>& e, const std::vector<glm::dvec3>& points, unsigned threads) {
  std::vector<cpu::V3<Coloured<S>>> p;
  p.reserve(points.size());
  for (const auto& q : points) p.emplace_back(Coloured<S>(static_cast<S>(q.x)), Coloured<S>(static_cast<S>(q.y)), Coloured<S>(static_cast<S>(q.z)));
  std::vector<Coloured<S>> d(points.size());
  e.distances_parallel(p.data(), p.size(), d.data(), threads);
  std::vector<ColourSample> out(points.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    out[i] = {glm::dvec3(d[i].c[0], d[i].c[1], d[i].c[2]), static_cast<double>(d[i].v), static_cast<double>(d[i].margin),
              static_cast<double>(d[i].slack)};
  return out;
}
template std::vector<ColourSample> colours_at(const Evaluator<Coloured<float>>&, const std::vector<glm::dvec3>&, unsigned);
template std::vector<ColourSample> colours_at(const Evaluator<Coloured<double>>&, const std::vector<glm::dvec3>&, unsigned);

std::vector<std::vector<double>> value_defaults(const Module& m) {
  std::vector<std::vector<double>> values(m.size());
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (n.is_shape) continue;
    if (n.is_const()) values[id] = n.data;
    else if (n.value_op() == ValueOp::Uniform) values[id] = m.params[static_cast<std::size_t>(n.attrs[attr::kParam])].default_value;
    else {
      std::vector<const std::vector<double>*> operands;
      for (NodeId a : n.args) operands.push_back(&values[a]);
      values[id] = apply_value_op<double>(n.value_op(), operands);
    }
  }
  return values;
}

DistanceGradient gradient_at(const Evaluator<Dual<double>>& e, const glm::dvec3& p) {
  using D = Dual<double>;
  D d = e.distance({D(p.x, 1, 0, 0), D(p.y, 0, 1, 0), D(p.z, 0, 0, 1)});
  return {d.v, {d.d[0], d.d[1], d.d[2]}};
}

glm::dvec3 finite_difference_gradient(const Evaluator<double>& e, const glm::dvec3& p, double h) {
  auto f = [&](double x, double y, double z) { return e.distance({x, y, z}); };
  return {(f(p.x + h, p.y, p.z) - f(p.x - h, p.y, p.z)) / (2 * h), (f(p.x, p.y + h, p.z) - f(p.x, p.y - h, p.z)) / (2 * h),
          (f(p.x, p.y, p.z + h) - f(p.x, p.y, p.z - h)) / (2 * h)};
}

}  // namespace sdfc
