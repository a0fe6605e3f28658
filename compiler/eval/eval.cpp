#include "eval/eval.h"

#include "eval/kinds_cpu.h"
#include "eval/value_math.h"

namespace sdfc {

template <typename T>
Evaluator<T>::Evaluator(const Module& m, const std::vector<std::vector<double>>& overrides) : module_(m) {
  values_.resize(m.size());
  for (NodeId id = 0; id < m.size(); ++id) {
    const Node& n = m.node(id);
    if (n.is_shape) continue;
    switch (n.value_op()) {
      case ValueOp::Const:
        for (double d : n.data) values_[id].push_back(static_cast<T>(d));
        break;
      case ValueOp::Uniform: {
        auto param = static_cast<std::size_t>(n.attrs[attr::kParam]);
        const auto& v = param < overrides.size() && !overrides[param].empty() ? overrides[param] : m.params[param].default_value;
        for (double d : v) values_[id].push_back(static_cast<T>(d));
        break;
      }
      default: {
        std::vector<const std::vector<T>*> operands;
        for (NodeId a : n.args) operands.push_back(&values_[a]);
        values_[id] = apply_value_op<T>(n.value_op(), operands);
      }
    }
  }
}

template <typename T>
typename Evaluator<T>::vec3 Evaluator<T>::v3(NodeId value) const {
  const auto& v = values_[value];
  return {v[0], v[1], v[2]};
}

template <typename T>
T Evaluator<T>::shape(NodeId id, const vec3& p) const {
  const Node& n = module_.node(id);
  auto kid = [&](std::size_t i, const vec3& q) { return shape(n.kids[i], q); };
  switch (n.kind()) {
    case KindId::Sphere: return cpu::sphere(p, f1(n.args[0]));
    case KindId::Box: return cpu::box(p, v3(n.args[0]));
    case KindId::RoundBox: return cpu::round_box(p, v3(n.args[0]), f1(n.args[1]));
    case KindId::Torus: return cpu::torus(p, f1(n.args[0]), f1(n.args[1]));
    case KindId::Capsule: return cpu::capsule(p, v3(n.args[0]), v3(n.args[1]), f1(n.args[2]));
    case KindId::CappedCylinder: return cpu::capped_cylinder(p, f1(n.args[0]), f1(n.args[1]));
    case KindId::CappedCone: return cpu::capped_cone(p, f1(n.args[0]), f1(n.args[1]), f1(n.args[2]));
    case KindId::Plane: return cpu::plane(p, v3(n.args[0]), f1(n.args[1]));
    case KindId::Ellipsoid: return cpu::ellipsoid(p, v3(n.args[0]));
    case KindId::Octahedron: return cpu::octahedron(p, f1(n.args[0]));
    case KindId::Union:
    case KindId::Intersection:
    case KindId::Subtraction: {
      T d = kid(0, p);
      for (std::size_t i = 1; i < n.kids.size(); ++i) {
        T di = kid(i, p);
        d = n.kind() == KindId::Union ? std::min(d, di) : n.kind() == KindId::Intersection ? std::max(d, di) : std::max(d, -di);
      }
      return d;
    }
    case KindId::SmoothUnion:
    case KindId::SmoothIntersection:
    case KindId::SmoothSubtraction: {
      T k = f1(n.args[0]);
      int kernel = n.attrs[attr::kKernel];
      T d = kid(0, p);
      for (std::size_t i = 1; i < n.kids.size(); ++i) {
        T di = kid(i, p);
        if (n.kind() == KindId::SmoothUnion) d = cpu::smin(kernel, d, di, k);
        else if (n.kind() == KindId::SmoothIntersection) d = -cpu::smin(kernel, -d, -di, k);
        else d = -cpu::smin(kernel, -d, di, k);
      }
      return d;
    }
    case KindId::Translate: return kid(0, p - v3(n.args[0]));
    case KindId::Rotate: {
      const auto& m = values_[n.args[0]];
      glm::mat<3, 3, T, glm::defaultp> mat(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
      return kid(0, mat * p);
    }
    case KindId::Scale: {
      T s = f1(n.args[0]);
      return kid(0, p / s) * s;
    }
    case KindId::Round: return kid(0, p) - f1(n.args[0]);
    case KindId::Onion: return std::fabs(kid(0, p)) - f1(n.args[0]);
    case KindId::Mirror: {
      vec3 o = v3(n.args[0]);
      vec3 q = p;
      for (int a = 0; a < 3; ++a)
        if (n.attrs[attr::kAxes] & (1 << a)) q[a] = std::fabs(q[a] - o[a]) + o[a];
      return kid(0, q);
    }
    case KindId::Repeat: {
      vec3 c = v3(n.args[0]);
      return kid(0, vec3(cpu::repeat_axis(p.x, c.x), cpu::repeat_axis(p.y, c.y), cpu::repeat_axis(p.z, c.z)));
    }
    case KindId::RepeatFinite: {
      vec3 s = v3(n.args[0]), c = v3(n.args[1]);
      return kid(0, vec3(cpu::repeat_finite_axis(p.x, s.x, c.x), cpu::repeat_finite_axis(p.y, s.y, c.y),
                         cpu::repeat_finite_axis(p.z, s.z, c.z)));
    }
    case KindId::Instances: {
      const auto& pos = values_[n.args[0]];
      T k = f1(n.args[1]);
      bool smooth = n.attrs[attr::kCombine] == 1;
      T d = T(kFarDistance);
      for (std::size_t i = 0; i + 2 < pos.size(); i += 3) {
        T di = kid(0, p - vec3(pos[i], pos[i + 1], pos[i + 2]));
        d = smooth ? cpu::smin(n.attrs[attr::kInstancesKernel], d, di, k) : std::min(d, di);
      }
      return d;
    }
    case KindId::Iterate:
    case KindId::Count: break;
  }
  throw InternalError("the evaluator has no implementation of " + kind_info(n.kind()).op);
}

template class Evaluator<float>;
template class Evaluator<double>;

}  // namespace sdfc
