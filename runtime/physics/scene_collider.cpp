#include "physics/scene_collider.h"

#include <algorithm>
#include <cmath>

#include "eval/eval.h"
#include "passes/pass.h"

namespace sdfc::physics {

namespace {
using V = std::array<double, 3>;
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

struct SceneCollider::Impl {
  Module module;  // the evaluator keeps a reference: the module lives here, beside it
  std::unique_ptr<Evaluator<Dual<double>>> eval;
  std::vector<cpu::V3<Dual<double>>> points;
  std::vector<Dual<double>> values;
  // touching()'s scratch, kept so that a step allocates nothing.
  std::vector<V> at, dirs;
  std::vector<Sample> samples;
  std::vector<std::size_t> open;

  // Distance (d / L) and unit gradient at each point, in one batch on one thread (deterministic).
  void evaluate(const std::vector<V>& where, double lipschitz, std::vector<Sample>& out) {
    using D = Dual<double>;
    const std::size_t n = where.size();
    points.resize(n);
    values.resize(n);
    for (std::size_t i = 0; i < n; ++i) points[i] = {D(where[i][0], 1, 0, 0), D(where[i][1], 0, 1, 0), D(where[i][2], 0, 0, 1)};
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

// How the second and later surfaces are found. The field at the centre names one surface, the
// nearest (a min picks one side of a groove even where both are equally near). To see past it, probe
// at q = c + k u, a direction u away from the known surfaces, and compare the field there with what
// the known surfaces alone would give, e(q) = min_j (d_j + n_j . (q - c)): the distance to the
// nearest of their planes (exact for planes; and along a smooth surface's normal a convex or concave
// surface's distance grows exactly as its tangent plane's). A value below e(q) means another surface
// is nearer q, and the probe's distance and gradient give its plane. A value at e(q), with u along
// the nearest normal, certifies that the probe's ball of radius e(q) around q holds no other surface:
// that ball holds the body's own free ball (radius d1 around c) and reaches past it on every side but
// the known surface's. This step's normals are not known when the batch is made, so the first probes
// look along the last step's (a body at rest or rolling turns far less than 5 degrees a step) and go
// in the same evaluator call as the centres: a call costs far more than a point (measured: 1.4 us a
// call of one point or of two on a plane, 2.4 and 2.8 us on the marble bowl), so a body on one
// surface pays one point more and no call more. Another round, one call for all such bodies, looks
// along the unit sum of the known normals, for bodies that found a new surface or whose nearest
// normal is more than 5 degrees from every last one (landing, rolling over an edge).
// A plane is taken only if
//  - its normal is more than 15 degrees from every known one: a distinct surface, not the curve of the
//    one already known (a bowl of radius 2.6 turns 7.5 degrees across a ball of 0.3),
//  - the centre is no nearer to it than to the nearest surface (less 1% of the radius): every face of
//    a groove or a corner passes (the field is their min, so d2 >= d1), while a plane through a convex
//    edge or a convex curve seen from the side is nearer than the surface itself and is refused (its
//    box would stand in the air beside the edge and push the body off it),
//  - it is within the body's reach.
// (tests/physics_scene_test.cpp: a V-groove, a corner of three faces, a ball beside a low block's edge.)
// A refusal in a later round ends the body's search (the probe cannot look past a surface it cannot
// use), as does a non-finite probe (outside the body: not a reason to reset it). Why not a ring of
// probes around the ball, or a second closest point with the first's neighbourhood cut out: a ring
// pays several points for every body on a plain floor and still misses faces between its points,
// and cutting a neighbourhood out of the field needs a field that can be edited, where this one is
// only evaluated. k = 2r: a face at a corner (90 degrees from the known one) is seen up to 2r further
// than the nearest, a face of a V opened to 135 degrees up to 0.59r, both beyond the reach of half
// a radius.
void SceneCollider::touching(const std::vector<Body>& bodies, std::vector<Touch>& out) {
  constexpr double kDistinctCos = 0.96592582628906831;  // cos 15 degrees
  constexpr double kAlignedCos = 0.99619469809174555;   // cos 5 degrees
  const std::size_t n = bodies.size();
  auto probe_at = [](const Body& b, const V& dir) {
    V q;
    for (int a = 0; a < 3; ++a) q[a] = b.centre[a] + 2.0 * b.radius * dir[a];
    return q;
  };
  // The probe's answer for a body looking along dir: true when it added a surface.
  auto take = [&](const Body& b, Touch& t, const V& dir, const Sample& s) {
    if (!s.finite || !s.has_normal || t.count >= kMaxSurfaces) return false;
    const double k = 2.0 * b.radius;
    double expected = INFINITY;
    for (std::size_t j = 0; j < t.count; ++j) expected = std::min(expected, t.surfaces[j].distance + k * dot(t.surfaces[j].normal, dir));
    if (s.distance >= expected - 1e-3 * b.radius) return false;
    const V& m = s.normal;
    const double h = s.distance - k * dot(m, dir);  // the centre's distance to the new plane
    for (std::size_t j = 0; j < t.count; ++j)
      if (dot(m, t.surfaces[j].normal) >= kDistinctCos) return false;
    if (h < t.surfaces[0].distance - 0.01 * b.radius || h - b.radius > b.reach) return false;
    t.surfaces[t.count++] = {m, h};
    return true;
  };
  auto& at = impl_->at;
  auto& samples = impl_->samples;
  at.resize(n);
  for (std::size_t i = 0; i < n; ++i) at[i] = bodies[i].centre;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < std::max<std::size_t>(1, bodies[i].last_count); ++j) at.push_back(probe_at(bodies[i], bodies[i].last[j]));
  impl_->evaluate(at, lipschitz_, samples);
  queries_ += static_cast<long long>(n);
  probes_ += static_cast<long long>(at.size() - n);
  out.assign(n, Touch{});
  auto& open = impl_->open;
  auto& dirs = impl_->dirs;
  open.clear();
  for (std::size_t i = 0, next_probe = n; i < n; ++i) {
    const Sample& s = samples[i];
    const Body& b = bodies[i];
    Touch& t = out[i];
    const std::size_t probes = std::max<std::size_t>(1, b.last_count);
    const std::size_t first = next_probe;
    next_probe += probes;
    if (!s.finite) {
      t.finite = false;
      continue;
    }
    if (s.distance - b.radius > b.reach) continue;
    t.surfaces[t.count++] = {s.has_normal ? s.normal : b.last[0], s.distance};
    bool found = false, aligned = false;
    for (std::size_t j = 0; j < probes; ++j) {
      found = take(b, t, b.last[j], samples[first + j]) || found;
      aligned = aligned || dot(b.last[j], t.surfaces[0].normal) >= kAlignedCos;
    }
    if ((found || !aligned) && t.count < kMaxSurfaces) open.push_back(i);
  }
  while (!open.empty()) {
    at.clear();
    dirs.clear();
    for (std::size_t i : open) {
      const Touch& t = out[i];
      V dir{0, 0, 0};
      for (std::size_t j = 0; j < t.count; ++j)
        for (int a = 0; a < 3; ++a) dir[a] += t.surfaces[j].normal[a];
      double len = std::sqrt(dot(dir, dir));
      if (len < 1e-9) dir = t.surfaces[0].normal;  // opposite faces (a slot): out along the nearest
      else
        for (double& x : dir) x /= len;
      dirs.push_back(dir);
      at.push_back(probe_at(bodies[i], dir));
    }
    impl_->evaluate(at, lipschitz_, samples);
    probes_ += static_cast<long long>(at.size());
    std::size_t kept = 0;
    for (std::size_t j = 0; j < open.size(); ++j)
      if (take(bodies[open[j]], out[open[j]], dirs[j], samples[j]) && out[open[j]].count < kMaxSurfaces) open[kept++] = open[j];
    open.resize(kept);
  }
}

}  // namespace sdfc::physics
