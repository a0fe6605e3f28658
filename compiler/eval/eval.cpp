#include "eval/eval.h"

#include <algorithm>
#include <thread>

#include "eval/value_math.h"

namespace sdfc {

template <typename T>
Evaluator<T>::Evaluator(const Module& m, const std::vector<std::vector<double>>& overrides)
    : module_(m), values_(m.size()), users_(m.size(), 0) {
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
    shape(run, module_.root, pts, out + start);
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
void Evaluator<T>::shape(Run& run, NodeId id, const Points& pts, T* out) const {
  if (users_[id] <= 1) return compute(run, id, pts, out);
  auto key = std::make_pair(id, pts.id);
  auto it = run.memo.find(key);
  if (it == run.memo.end()) {
    std::vector<T> result(pts.p.size());
    compute(run, id, pts, result.data());
    it = run.memo.emplace(key, std::move(result)).first;
  }
  std::copy(it->second.begin(), it->second.end(), out);
}

template <typename T>
void Evaluator<T>::compute(Run& run, NodeId id, const Points& pts, T* out) const {
  const Node& n = module_.node(id);
  const std::size_t count = pts.p.size();
  const auto& p = pts.p;
  auto lift = [](cpu::V3<S> v) { return vec3(T(v.x), T(v.y), T(v.z)); };
  auto a0 = [&] { return T(f1(n.args[0])); };
  auto a1 = [&] { return T(f1(n.args[1])); };
  auto a2 = [&] { return T(f1(n.args[2])); };
  // Children evaluated at transformed points: `map` fills the new points.
  auto child_at = [&](std::size_t kid, auto map, T* dst) {
    Points q = derive(run, count);
    for (std::size_t i = 0; i < count; ++i) q.p[i] = map(p[i]);
    shape(run, n.kids[kid], q, dst);
  };
  switch (n.kind()) {
    case KindId::Sphere: { T r = a0(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::sphere(p[i], r); return; }
    case KindId::Box: { vec3 b = lift(v3(n.args[0])); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::box(p[i], b); return; }
    case KindId::RoundBox: {
      vec3 b = lift(v3(n.args[0]));
      T r = a1();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::round_box(p[i], b, r);
      return;
    }
    case KindId::Torus: { T R = a0(), r = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::torus(p[i], R, r); return; }
    case KindId::Capsule: {
      vec3 a = lift(v3(n.args[0])), b = lift(v3(n.args[1]));
      T r = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::capsule(p[i], a, b, r);
      return;
    }
    case KindId::CappedCylinder: { T h = a0(), r = a1(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::capped_cylinder(p[i], h, r); return; }
    case KindId::CappedCone: {
      T h = a0(), r1 = a1(), r2 = a2();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::capped_cone(p[i], h, r1, r2);
      return;
    }
    case KindId::Plane: {
      vec3 nn = lift(v3(n.args[0]));
      T o = a1();
      for (std::size_t i = 0; i < count; ++i) out[i] = cpu::plane(p[i], nn, o);
      return;
    }
    case KindId::Ellipsoid: { vec3 r = lift(v3(n.args[0])); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::ellipsoid(p[i], r); return; }
    case KindId::Octahedron: { T s = a0(); for (std::size_t i = 0; i < count; ++i) out[i] = cpu::octahedron(p[i], s); return; }
    case KindId::Union:
    case KindId::Intersection:
    case KindId::Subtraction:
    case KindId::SmoothUnion:
    case KindId::SmoothIntersection:
    case KindId::SmoothSubtraction: {
      shape(run, n.kids[0], pts, out);
      std::vector<T> di(count);
      KindId k = n.kind();
      T blend = n.args.empty() ? T(0) : a0();
      int kernel = n.attrs.empty() ? 0 : n.attrs[attr::kKernel];
      for (std::size_t c = 1; c < n.kids.size(); ++c) {
        shape(run, n.kids[c], pts, di.data());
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
      return;
    }
    case KindId::Translate: {
      vec3 o = lift(v3(n.args[0]));
      return child_at(0, [&](const vec3& q) { return q - o; }, out);
    }
    case KindId::Rotate: {
      const auto& m = values_[n.args[0]];
      T c[9];
      for (int i = 0; i < 9; ++i) c[i] = T(m[static_cast<std::size_t>(i)]);
      // Column-major, as GLSL: (M * q).x = c[0]*q.x + c[3]*q.y + c[6]*q.z.
      return child_at(0, [&](const vec3& q) {
        return vec3(c[0] * q.x + c[3] * q.y + c[6] * q.z, c[1] * q.x + c[4] * q.y + c[7] * q.z,
                    c[2] * q.x + c[5] * q.y + c[8] * q.z);
      }, out);
    }
    case KindId::Scale: {
      T s = a0();
      child_at(0, [&](const vec3& q) { return q / s; }, out);
      for (std::size_t i = 0; i < count; ++i) out[i] = out[i] * s;
      return;
    }
    case KindId::Round:
    case KindId::Onion: {
      T r = a0();
      shape(run, n.kids[0], pts, out);
      bool onion = n.kind() == KindId::Onion;
      for (std::size_t i = 0; i < count; ++i) out[i] = (onion ? cpu::abs_(out[i]) : out[i]) - r;
      return;
    }
    case KindId::Mirror: {
      vec3 o = lift(v3(n.args[0]));
      int axes = n.attrs[attr::kAxes];
      return child_at(0, [&](const vec3& q) {
        vec3 r = q;
        for (int a = 0; a < 3; ++a)
          if (axes & (1 << a)) r[a] = cpu::abs_(r[a] - o[a]) + o[a];
        return r;
      }, out);
    }
    case KindId::Repeat: {
      vec3 c = lift(v3(n.args[0]));
      return child_at(0, [&](const vec3& q) {
        return vec3(cpu::repeat_axis(q.x, c.x), cpu::repeat_axis(q.y, c.y), cpu::repeat_axis(q.z, c.z));
      }, out);
    }
    case KindId::RepeatFinite: {
      vec3 s = lift(v3(n.args[0])), c = lift(v3(n.args[1]));
      return child_at(0, [&](const vec3& q) {
        return vec3(cpu::repeat_finite_axis(q.x, s.x, c.x), cpu::repeat_finite_axis(q.y, s.y, c.y),
                    cpu::repeat_finite_axis(q.z, s.z, c.z));
      }, out);
    }
    case KindId::Instances: {
      const auto& pos = values_[n.args[0]];
      T k = a1();
      bool smooth = n.attrs[attr::kCombine] == 1;
      int kernel = n.attrs[attr::kInstancesKernel];
      // As the GLSL: the first instance seeds the result, the rest are combined into it in order.
      std::fill(out, out + count, T(static_cast<S>(kFarDistance)));
      std::vector<T> di(count);
      for (std::size_t j = 0; j + 2 < pos.size(); j += 3) {
        vec3 o(T(pos[j]), T(pos[j + 1]), T(pos[j + 2]));
        child_at(0, [&](const vec3& q) { return q - o; }, j == 0 ? out : di.data());
        if (j == 0) continue;
        for (std::size_t i = 0; i < count; ++i) out[i] = smooth ? cpu::smin(kernel, out[i], di[i], k) : cpu::min_(out[i], di[i]);
      }
      return;
    }
    case KindId::Iterate:
    case KindId::Count: break;
  }
  throw InternalError("the evaluator has no implementation of " + kind_info(n.kind()).op);
}

template class Evaluator<float>;
template class Evaluator<double>;
template class Evaluator<Dual<double>>;
template class Evaluator<Dual<float>>;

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
