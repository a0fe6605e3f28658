#include "eval/eval.h"

#include <algorithm>
#include <thread>

#include "eval/value_math.h"

namespace sdfc {

template <typename T>
Evaluator<T>::Evaluator(const Module& m, const std::vector<std::vector<double>>& overrides, bool cull)
    : module_(m), values_(m.size()), users_(m.size(), 0) {
  // Without tables: they are how the shader writes a union's children, and one hierarchy over all
  // of them culls best here. A hard union's value does not depend on the hierarchy (a skipped child
  // is farther than the minimum), so the values are the shader's either way.
  if (cull) cull_ = plan_culling(m, false);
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
Task<> Evaluator<T>::compute(Run& run, NodeId id, const Points& pts, T* out) const {
  const Node& n = module_.node(id);
  const std::size_t count = pts.p.size();
  const auto& p = pts.p;
  auto lift = [](cpu::V3<S> v) { return vec3(T(v.x), T(v.y), T(v.z)); };
  auto a0 = [&] { return T(f1(n.args[0])); };
  auto a1 = [&] { return T(f1(n.args[1])); };
  auto a2 = [&] { return T(f1(n.args[2])); };
  // The points a child is evaluated at: `map` of each point (co_await shape(run, kid, q, out) then).
  auto mapped = [&](auto map) {
    Points q = derive(run, count);
    for (std::size_t i = 0; i < count; ++i) q.p[i] = map(p[i]);
    return q;
  };
  switch (n.kind()) {
    case KindId::Sphere: { T r = a0(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::sphere(p[i], r); co_return; }
    case KindId::Box: { vec3 b = lift(v3(n.args[0])); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::box(p[i], b); co_return; }
    case KindId::RoundBox: {
      vec3 b = lift(v3(n.args[0]));
      T r = a1();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::round_box(p[i], b, r);
      co_return;
    }
    case KindId::Torus: { T R = a0(), r = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::torus(p[i], R, r); co_return; }
    case KindId::Capsule: {
      vec3 a = lift(v3(n.args[0])), b = lift(v3(n.args[1]));
      T r = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::capsule(p[i], a, b, r);
      co_return;
    }
    case KindId::CappedCylinder: { T h = a0(), r = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::capped_cylinder(p[i], h, r); co_return; }
    case KindId::CappedCone: {
      T h = a0(), r1 = a1(), r2 = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::capped_cone(p[i], h, r1, r2);
      co_return;
    }
    case KindId::Plane: {
      vec3 nn = lift(v3(n.args[0]));
      T o = a1();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::plane(p[i], nn, o);
      co_return;
    }
    case KindId::Ellipsoid: { vec3 r = lift(v3(n.args[0])); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::ellipsoid(p[i], r); co_return; }
    case KindId::Octahedron: { T s = a0(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::octahedron(p[i], s); co_return; }
    case KindId::BoxFrame: {
      vec3 b = lift(v3(n.args[0]));
      T e = a1();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::box_frame(p[i], b, e);
      co_return;
    }
    case KindId::HexPrism: { T r = a0(), h = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::hex_prism(p[i], r, h); co_return; }
    case KindId::OctagonPrism: { T r = a0(), h = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::octagon_prism(p[i], r, h); co_return; }
    case KindId::TriPrism: { T r = a0(), h = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::tri_prism(p[i], r, h); co_return; }
    case KindId::Link: {
      T le = a0(), r1 = a1(), r2 = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::link(p[i], le, r1, r2);
      co_return;
    }
    case KindId::RoundCone: {
      T r1 = a0(), r2 = a1(), h = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::round_cone(p[i], r1, r2, h);
      co_return;
    }
    case KindId::CappedTorus: {
      T R = a0(), r = a1();
      vec3 sc = lift(v3(n.args[2]));
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::capped_torus(p[i], R, r, sc);
      co_return;
    }
    case KindId::CutSphere: { T r = a0(), h = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::cut_sphere(p[i], r, h); co_return; }
    case KindId::CutHollowSphere: {
      T r = a0(), h = a1(), t = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::cut_hollow_sphere(p[i], r, h, t);
      co_return;
    }
    case KindId::Pyramid: { T b = a0(), h = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::pyramid(p[i], b, h); co_return; }
    case KindId::Rhombus: {
      T la = a0(), lb = a1(), h = a2(), ra = T(f1(n.args[3]));
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::rhombus(p[i], la, lb, h, ra);
      co_return;
    }
    case KindId::RoundedCylinder: {
      T h = a0(), r = a1(), rr = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::rounded_cylinder(p[i], h, r, rr);
      co_return;
    }
    case KindId::SolidAngle: {
      T r = a0();
      vec3 sc = lift(v3(n.args[1]));
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::solid_angle(p[i], r, sc);
      co_return;
    }
    case KindId::InfiniteCylinder: { T r = a0(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::infinite_cylinder(p[i], r); co_return; }
    case KindId::Triangle: {
      vec3 a = lift(v3(n.args[0])), b = lift(v3(n.args[1])), c = lift(v3(n.args[2]));
      T t = T(f1(n.args[3]));
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::triangle(p[i], a, b, c, t);
      co_return;
    }
    case KindId::Union:
    case KindId::SmoothUnion:
      if (const UnionCulling* plan = cull_.find(id)) {
        co_await culled_union(run, n, *plan, pts, out);
        co_return;
      }
      [[fallthrough]];
    case KindId::Intersection:
    case KindId::Subtraction:
    case KindId::SmoothIntersection:
    case KindId::SmoothSubtraction: {
      co_await shape(run, n.kids[0], pts, out);
      std::vector<T> di(count);
      KindId k = n.kind();
      T blend = n.args.empty() ? T(0) : a0();
      int kernel = n.attrs.empty() ? 0 : n.attrs[attr::kKernel];
      for (std::size_t c = 1; c < n.kids.size(); ++c) {
        co_await shape(run, n.kids[c], pts, di.data());
        for (std::size_t i = 0; i < count; ++i) {
          T& d = out[i];
          switch (k) {
            case KindId::Union: d = cpu::min_(d, di[i]); break;
            case KindId::Intersection: d = cpu::max_(d, di[i]); break;
            case KindId::Subtraction: d = cpu::max_(d, -di[i]); break;
            case KindId::SmoothUnion: d = cpu::smin(kernel, d, di[i], blend); break;
            case KindId::SmoothIntersection: d = -cpu::smin(kernel, -d, -di[i], blend); break;
            default: d = -cpu::smin(kernel, -d, di[i], blend); break;
          }
        }
      }
      co_return;
    }
    case KindId::Translate: {
      vec3 o = lift(v3(n.args[0]));
      Points q = mapped([&](const vec3& x) { return x - o; });
      co_await shape(run, n.kids[0], q, out);
      co_return;
    }
    case KindId::Rotate: {
      const auto& m = values_[n.args[0]];
      T c[9];
      for (int i = 0; i < 9; ++i) c[i] = T(m[static_cast<std::size_t>(i)]);
      // Column-major, as GLSL: (M * q).x = c[0]*q.x + c[3]*q.y + c[6]*q.z.
      Points q = mapped([&](const vec3& x) {
        return vec3(c[0] * x.x + c[3] * x.y + c[6] * x.z, c[1] * x.x + c[4] * x.y + c[7] * x.z,
                    c[2] * x.x + c[5] * x.y + c[8] * x.z);
      });
      co_await shape(run, n.kids[0], q, out);
      co_return;
    }
    // The child's point and the value saturate at the largest float where they overflow (issue 26:
    // scale 1e-6 at x = 1e33 made p / s = 1e39, and inf - inf inside a child is NaN), exactly as
    // the shader clamps them: where finite, the same bits. The saturated point is the nearest point
    // of the box of floats, no farther than p / s from any surface inside that box (clamping each
    // coordinate projects onto the box), so s times the child's value there never overestimates (a
    // stretch's stays within its factor); a value past the largest float is the largest float, below
    // it (spec/nodes.md, `scale`).
    case KindId::Scale: {
      T s = a0();
      Points q = mapped([&](const vec3& x) { return cpu::vsaturate(x / s); });
      co_await shape(run, n.kids[0], q, out);
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::saturate(out[i] * s);
      co_return;
    }
    case KindId::Stretch: {
      vec3 s = lift(v3(n.args[0]));
      T largest = cpu::max_(s.x, cpu::max_(s.y, s.z));
      Points q = mapped([&](const vec3& x) { return cpu::vsaturate(x / s); });
      co_await shape(run, n.kids[0], q, out);
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::saturate(out[i] * largest);
      co_return;
    }
    case KindId::Twist:
    case KindId::Bend: {
      T rate = a0(), radius = a1();
      const bool twist = n.kind() == KindId::Twist;
      std::vector<T> excess(count);
      Points q = derive(run, count);
      for (std::size_t i = 0; i < count; ++i)
        q.p[i] = twist ? cpu::twisted(p[i], rate, radius, excess[i]) : cpu::bent(p[i], rate, radius, excess[i]);
      co_await shape(run, n.kids[0], q, out);
      // Saturated: a point past the largest float from the axis is pulled in by about that much.
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::saturate(out[i] + excess[i]);
      co_return;
    }
    case KindId::Displace: {
      T a = a0(), f = a1();
      co_await shape(run, n.kids[0], pts, out);
      for (std::size_t i = 0; i < count; ++i) out[i] = out[i] + cpu::displacement(p[i], a, f);
      co_return;
    }
    case KindId::Color: {
      co_await shape(run, n.kids[0], pts, out);
      const auto& rgb = values_[n.args[0]];
      for (std::size_t i = 0; i < count; ++i) cpu::paint(out[i], rgb.data());
      co_return;
    }
    case KindId::Round:
    case KindId::Onion: {
      T r = a0();
      co_await shape(run, n.kids[0], pts, out);
      bool onion = n.kind() == KindId::Onion;
      for (std::size_t i = 0; i < count; ++i) out[i] = (onion ? cpu::abs_(out[i]) : out[i]) - r;
      co_return;
    }
    case KindId::Mirror: {
      vec3 o = lift(v3(n.args[0]));
      int axes = n.attrs[attr::kAxes];
      Points q = mapped([&](const vec3& x) {
        vec3 r = x;
        for (int a = 0; a < 3; ++a)
          if (axes & (1 << a)) r[a] = cpu::abs_(r[a] - o[a]) + o[a];
        return r;
      });
      co_await shape(run, n.kids[0], q, out);
      co_return;
    }
    case KindId::Repeat: {
      vec3 c = lift(v3(n.args[0]));
      Points q = mapped([&](const vec3& x) {
        return vec3(cpu::repeat_axis(x.x, c.x), cpu::repeat_axis(x.y, c.y), cpu::repeat_axis(x.z, c.z));
      });
      co_await shape(run, n.kids[0], q, out);
      co_return;
    }
    case KindId::RepeatFinite: {
      vec3 s = lift(v3(n.args[0])), c = lift(v3(n.args[1]));
      Points q = mapped([&](const vec3& x) {
        return vec3(cpu::repeat_finite_axis(x.x, s.x, c.x), cpu::repeat_finite_axis(x.y, s.y, c.y),
                    cpu::repeat_finite_axis(x.z, s.z, c.z));
      });
      co_await shape(run, n.kids[0], q, out);
      co_return;
    }
    case KindId::Instances: {
      if (const InstancesCulling* plan = cull_.find_instances(id)) {
        co_await culled_instances(run, n, *plan, instance_groups_.at(id), pts, out);
        co_return;
      }
      const auto& pos = values_[n.args[0]];
      T k = a1();
      bool smooth = n.attrs[attr::kCombine] == 1;
      int kernel = n.attrs[attr::kInstancesKernel];
      const auto colours = instance_colours(n);
      // As the GLSL: the first instance seeds the result, the rest are combined into it in order.
      std::fill(out, out + count, T(static_cast<S>(kFarDistance)));
      std::vector<T> di(count);
      for (std::size_t j = 0; j + 2 < pos.size(); j += 3) {
        vec3 o{T(pos[j]), T(pos[j + 1]), T(pos[j + 2])};  // braces: clang reads the parenthesized form as a function declaration
        Points q = mapped([&](const vec3& x) { return x - o; });
        T* copy = j == 0 ? out : di.data();
        co_await shape(run, n.kids[0], q, copy);
        if (!colours.empty())
          for (std::size_t i = 0; i < count; ++i) cpu::paint(copy[i], colours.data() + j);
        if (j == 0) continue;
        for (std::size_t i = 0; i < count; ++i) out[i] = smooth ? cpu::smin(kernel, out[i], di[i], k) : cpu::min_(out[i], di[i]);
      }
      co_return;
    }
    case KindId::Iterate:
    case KindId::Count: break;
  }
  throw InternalError("the evaluator has no implementation of " + kind_info(n.kind()).op);
}

// The culled union, as glsl/kinds_glsl.cpp writes it: the first child in the plan's order seeds the
// value, then each group of the hierarchy is tested, in order, against the value so far, for the
// points still in it; a leaf's children are evaluated at its points and folded in.
template <typename T>
Task<> Evaluator<T>::culled_union(Run& run, const Node& n, const UnionCulling& plan, const Points& pts, T* out) const {
  const std::size_t count = pts.p.size();
  co_await shape(run, n.kids[plan.order[0]], pts, out);
  const bool smooth = n.kind() == KindId::SmoothUnion;
  const T blend = smooth ? T(f1(n.args[0])) : T(0);
  const int kernel = smooth ? n.attrs[attr::kKernel] : 0;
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
      for (std::size_t j = 0; j < v.points.size(); ++j) {
        T& d = out[v.points[j]];
        d = smooth ? cpu::smin(kernel, d, di[j], blend) : cpu::min_(d, di[j]);
      }
    }
  }
}

// Culled instances, as glsl/kinds_glsl.cpp writes them: the first position seeds the value; each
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
