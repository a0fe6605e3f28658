#include "physics/scene_collider.h"

#include <cmath>

#include "eval/eval.h"
#include "passes/pass.h"

namespace sdfc::physics {

struct SceneCollider::Impl {
  Module module;  // the evaluator keeps a reference: the module lives here, beside it
  std::unique_ptr<Evaluator<Dual<double>>> eval;
  std::vector<cpu::V3<Dual<double>>> points;
  std::vector<Dual<double>> values;
};

SceneCollider::SceneCollider(const Scene& scene, const std::vector<int>& driven) : impl_(std::make_unique<Impl>()) {
  impl_->module = optimize(without_params(lower_scene(scene), driven));
  impl_->eval = std::make_unique<Evaluator<Dual<double>>>(impl_->module);
  bounds_ = scene_bounds(impl_->module);
  // The field is a bound with gradient norm at most L: d / L never exceeds the true distance.
  lipschitz_ = std::max(1.0, scene_lipschitz(impl_->module));
}

SceneCollider::~SceneCollider() = default;

void SceneCollider::set_param_values(const std::vector<std::vector<double>>& values) {
  if (values == values_) return;
  values_ = values;
  impl_->eval = std::make_unique<Evaluator<Dual<double>>>(impl_->module, values_);
}

bool SceneCollider::may_touch(const std::array<double, 3>& p, double r, double reach) const {
  if (bounds_.empty) return false;
  // Outside the box the value is at least growth * the distance to it (catalogue/bounds.h).
  return bounds_.growth * bounds_.distance(p) <= r + reach;
}

void SceneCollider::query(const std::vector<std::array<double, 3>>& centres, std::vector<Sample>& out) {
  using D = Dual<double>;
  const std::size_t n = centres.size();
  impl_->points.resize(n);
  impl_->values.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    impl_->points[i] = {D(centres[i][0], 1, 0, 0), D(centres[i][1], 0, 1, 0), D(centres[i][2], 0, 0, 1)};
  impl_->eval->distances(impl_->points.data(), n, impl_->values.data());  // one thread: deterministic
  queries_ += static_cast<long long>(n);
  out.assign(n, Sample{});
  for (std::size_t i = 0; i < n; ++i) {
    const D& v = impl_->values[i];
    Sample& s = out[i];
    s.distance = v.v / lipschitz_;
    double g = std::sqrt(v.d[0] * v.d[0] + v.d[1] * v.d[1] + v.d[2] * v.d[2]);
    s.finite = std::isfinite(v.v) && std::isfinite(g);
    if (!s.finite) continue;
    s.has_normal = g > 1e-9;
    if (s.has_normal) s.normal = {v.d[0] / g, v.d[1] / g, v.d[2] / g};
  }
}

}  // namespace sdfc::physics
