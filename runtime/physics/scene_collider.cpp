#include "physics/scene_collider.h"

#include <algorithm>
#include <cmath>

#include "eval/eval.h"
#include "passes/pass.h"

namespace sdfc::physics {

struct SceneCollider::Impl {
  Module module;  // the evaluator keeps a reference: the module lives here, beside it
  std::unique_ptr<Evaluator<Dual<double>>> eval;
  std::vector<cpu::V3<Dual<double>>> points;
  std::vector<Dual<double>> values;

  // Distance (d / L) and unit gradient at each point, in one batch on one thread (deterministic).
  void evaluate(const std::vector<std::array<double, 3>>& at, double lipschitz, std::vector<Sample>& out) {
    using D = Dual<double>;
    const std::size_t n = at.size();
    points.resize(n);
    values.resize(n);
    for (std::size_t i = 0; i < n; ++i) points[i] = {D(at[i][0], 1, 0, 0), D(at[i][1], 0, 1, 0), D(at[i][2], 0, 0, 1)};
    eval->distances(points.data(), n, values.data());
    out.assign(n, Sample{});
    for (std::size_t i = 0; i < n; ++i) {
      const D& v = values[i];
      Sample& s = out[i];
      s.distance = v.v / lipschitz;
      double g = std::sqrt(v.d[0] * v.d[0] + v.d[1] * v.d[1] + v.d[2] * v.d[2]);
      s.finite = std::isfinite(v.v) && std::isfinite(g);
      if (!s.finite) continue;
      s.has_normal = g > 1e-9;
      if (s.has_normal) s.normal = {v.d[0] / g, v.d[1] / g, v.d[2] / g};
    }
  }
};

SceneCollider::SceneCollider(const Scene& scene, const std::vector<int>& driven) : impl_(std::make_unique<Impl>()) {
  impl_->module = optimize(without_params(lower_scene(scene), driven));
  // The animated params the static field reads (a uniform node names its param); the optimizer has
  // dropped the nodes nothing uses, so an animation of colour alone, or of a driven body's own shape,
  // is not here and costs nothing.
  std::vector<bool> read(impl_->module.params.size(), false);
  for (const Node& n : impl_->module.nodes())
    if (!n.is_shape && n.value_op() == ValueOp::Uniform && !n.attrs.empty() && n.attrs[attr::kParam] >= 0 &&
        static_cast<std::size_t>(n.attrs[attr::kParam]) < read.size())
      read[static_cast<std::size_t>(n.attrs[attr::kParam])] = true;
  for (std::size_t i = 0; i < read.size(); ++i)
    if (read[i] && impl_->module.params[i].animated()) animated_.push_back({i, impl_->module.params[i]});
  rebuild();
  if (!impl_->eval) impl_->eval = std::make_unique<Evaluator<Dual<double>>>(impl_->module, values_);
  bounds_ = scene_bounds(impl_->module);
  // The field is a bound with gradient norm at most L: d / L never exceeds the true distance.
  lipschitz_ = std::max(1.0, scene_lipschitz(impl_->module));
}

SceneCollider::~SceneCollider() = default;

void SceneCollider::rebuild() {
  std::vector<std::vector<double>> v = given_;
  if (!animated_.empty()) {
    v.resize(impl_->module.params.size());
    for (const auto& [i, p] : animated_) v[i] = {p.value_at(time_)};
  }
  if (v == values_ && impl_->eval) return;
  values_ = std::move(v);
  impl_->eval = std::make_unique<Evaluator<Dual<double>>>(impl_->module, values_);
}

void SceneCollider::set_param_values(const std::vector<std::vector<double>>& values) {
  if (values == given_) return;
  given_ = values;
  rebuild();
}

void SceneCollider::set_time(double t) {
  if (animated_.empty() || t == time_) return;
  time_ = t;
  rebuild();
}

bool SceneCollider::may_touch(const std::array<double, 3>& p, double r, double reach) const {
  if (bounds_.empty) return false;
  // Outside the box the value is at least growth * the distance to it (catalogue/bounds.h).
  return bounds_.growth * bounds_.distance(p) <= r + reach;
}

void SceneCollider::query(const std::vector<std::array<double, 3>>& centres, std::vector<Sample>& out) {
  impl_->evaluate(centres, lipschitz_, out);
  queries_ += static_cast<long long>(centres.size());
}

namespace {
using V = std::array<double, 3>;
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

// How the second and later surfaces are found. The field at the centre names one surface, the
// nearest (a min picks one side of a groove even where both are equally near). To see past it, probe
// where the known surfaces cannot be what the field reports: at q = c + k b, b the unit sum of the
// known normals (away from all of them). If the known surfaces were the only ones near, the field at
// q would be the distance to the nearest of their planes, e(q) = min_j (d_j + n_j . (q - c)) (exact
// for planes, and along a smooth surface's normal too: the first probe goes straight out along n1,
// where a convex or concave surface's distance grows exactly as its tangent plane's). A value below
// e(q) means another surface is nearer q: the probe's own distance and gradient give its plane. The
// probe's ball of radius e(q) around q holds the body's own free ball (radius d1 around c), so one
// probe certifies that no other surface lies anywhere in it: a body on one surface pays one probe.
// A plane is taken only if
//  - its normal is more than 15 degrees from every known one: a distinct surface, not the curve of the
//    one already known (a bowl of radius 2.6 turns 7.5 degrees across a ball of 0.3),
//  - the centre is no nearer to it than to the nearest surface (less 1% of the radius): every face of
//    a groove or a corner passes (the field is their min, so d2 >= d1), while a plane through a convex
//    edge or a convex curve seen from the side is nearer than the surface itself and is refused (its
//    box would stand in the air beside the edge and push the body off it),
//  - it is within the body's reach.
// The first refusal ends the body's search (the probe cannot look past a surface it cannot use).
// Why not a ring of probes around the ball or a second closest point with the first's neighbourhood
// cut out: a ring pays several probes for every body on a plain floor, and cutting a neighbourhood
// out of a field needs a field that can be edited, where this one is only evaluated. k = 2r: a face
// at a corner (90 degrees) is seen up to 2r further than the nearest, a face of a V opened to 135
// degrees up to 0.59r, both beyond the reach of half a radius for resting contact.
void SceneCollider::touching(const std::vector<Body>& bodies, std::vector<Touch>& out) {
  constexpr double kDistinctCos = 0.96592582628906831;  // cos 15 degrees
  const std::size_t n = bodies.size();
  std::vector<V> at(n);
  for (std::size_t i = 0; i < n; ++i) at[i] = bodies[i].centre;
  std::vector<Sample> samples;
  query(at, samples);
  out.assign(n, Touch{});
  std::vector<std::size_t> open;  // bodies that may touch more surfaces
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = samples[i];
    const Body& b = bodies[i];
    if (!s.finite) {
      out[i].finite = false;
      continue;
    }
    if (s.distance - b.radius > b.reach) continue;
    out[i].surfaces.push_back({s.has_normal ? s.normal : b.fallback, s.distance});
    open.push_back(i);
  }
  std::vector<std::size_t> next;
  std::vector<double> expected;
  while (!open.empty()) {
    at.clear();
    expected.clear();
    for (std::size_t i : open) {
      const Body& b = bodies[i];
      const auto& known = out[i].surfaces;
      V dir{0, 0, 0};
      for (const Surface& s : known)
        for (int a = 0; a < 3; ++a) dir[a] += s.normal[a];
      double len = std::sqrt(dot(dir, dir));
      if (len < 1e-9) dir = known[0].normal;  // opposite faces (a slot): out along the nearest
      else
        for (double& x : dir) x /= len;
      const double k = 2.0 * b.radius;
      V q;
      for (int a = 0; a < 3; ++a) q[a] = b.centre[a] + k * dir[a];
      double e = INFINITY;
      for (const Surface& s : known) e = std::min(e, s.distance + k * dot(s.normal, dir));
      at.push_back(q);
      expected.push_back(e);
    }
    impl_->evaluate(at, lipschitz_, samples);
    probes_ += static_cast<long long>(at.size());
    next.clear();
    for (std::size_t j = 0; j < open.size(); ++j) {
      const std::size_t i = open[j];
      const Body& b = bodies[i];
      const Sample& s = samples[j];
      auto& known = out[i].surfaces;
      if (!s.finite || !s.has_normal || s.distance >= expected[j] - 1e-3 * b.radius) continue;
      const V& m = s.normal;
      V to_centre;
      for (int a = 0; a < 3; ++a) to_centre[a] = b.centre[a] - at[j][a];
      const double h = s.distance + dot(m, to_centre);  // the centre's distance to the new plane
      bool distinct = true;
      for (const Surface& k : known) distinct = distinct && dot(m, k.normal) < kDistinctCos;
      if (!distinct || h < known[0].distance - 0.01 * b.radius || h - b.radius > b.reach) continue;
      known.push_back({m, h});
      if (known.size() < kMaxSurfaces) next.push_back(i);
    }
    open.swap(next);
  }
}

}  // namespace sdfc::physics
