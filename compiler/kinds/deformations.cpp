// The deformations whose Lipschitz factor exceeds 1 (the full shader steps d / L): stretch, displace,
// and the turning twist and bend.
#include <algorithm>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using namespace cpu;
using V3d = cpu::V3<double>;

// ---- stretch
namespace {

// As scale, per axis (kinds/transforms.cpp says why point and value saturate).
struct StretchBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    return [s = a.v3("factor")](V3<T> x) { return vsaturate(x / s); };
  }
  template <typename T> static auto from_child(const Args<T>& a) {
    const V3<T> s = a.v3("factor");
    return [largest = max_(s.x, max_(s.y, s.z))](V3<T>, T d) { return saturate(d * largest); };
  }
};

Task<std::string> emit_stretch(KindEmitter& w, std::string p) {
  std::string s = w.arg("factor");
  std::string d = co_await w.child(0, w.point(glsl_saturated(p + " / " + s)));
  co_return w.dist(glsl_saturated(d + " * max(" + s + ".x, max(" + s + ".y, " + s + ".z))"));
}

// As scale, per axis: the point divided by each factor, the child's value times the largest.
void stretch_tolerance(ToleranceSite& t, std::size_t) {
  V3d s = t.args->v3("factor");
  double lo = std::min({std::fabs(s.x), std::fabs(s.y), std::fabs(s.z)});
  double hi = std::max({std::fabs(s.x), std::fabs(s.y), std::fabs(s.z)});
  t.sens = lo != 0.0 ? 3.0 * (1.0 + t.mq) * hi / lo : 0.0;
  t.moved_scale = lo != 0.0 ? 1.0 / lo : 0.0;
  t.branch(0, V3d(t.q.x / s.x, t.q.y / s.y, t.q.z / s.z), hi);
}

// stretch: s * child(p / s) with s the largest factor: the gradient is max(s) * grad(child)(p / s) / s,
// at most max(s) / min(s) times the child's bound.
double stretch_lipschitz(const BoundsInput& in, double children) {
  double lo = INFINITY, hi = 0;
  for (const Interval& c : in.args[0]) lo = std::min(lo, c.lo), hi = std::max(hi, c.hi);
  return lo > 0 ? children * hi / lo : INFINITY;
}

// max(s) child(p / s) >= max(s) growth distance(p / s, box) >= growth distance(p, s box): the child's
// box scaled per axis (both ends of each factor's range), growth unchanged.
Bounds stretch_bounds(const BoundsInput& in) { return scaled(in.kids[0], {in.args[0][0], in.args[0][1], in.args[0][2]}); }

}  // namespace

SDFC_KIND(Stretch, "stretch", 41);
template <> NodeKind define_kind<KindId::Stretch>() {
  NodeKind k{KindId::Stretch, "stretch", Category::Transform, "scales the child by a factor per axis",
             "child(p / factor) * max(factor)", Exactness::Scaled,
             "exact along the largest factor's axis for an exact child; elsewhere up to max / min times the distance. A stretched box, "
             "sphere, ellipsoid, or y-axis cylinder or prism stretched equally in x and z is lowered to that kind stretched (spec/nodes.md, "
             "\"Local Lipschitz factors\")",
             {vec("factor", kScaleFactor, "scale factor per axis"), child()}};
  k.lipschitz_rule = stretch_lipschitz;
  k.lipschitz_doc = "max(factor) / min(factor) × children's";
  k.bounds = stretch_bounds;
  k.bounds_doc = "the child's box scaled per axis by both ends of each factor's range";
  k.tolerance = stretch_tolerance;
  k.placement = FactorPlacement::PassesThrough;  // max(s) * child(p / s): a positive scaling of the value
  k.cpu = cpu_body<StretchBody>(Form::Map);
  k.glsl = glsl_emit(emit_stretch);
  return k;
}

// ---- displace
namespace {

// displace's offset: a sin(f x) sin(f y) sin(f z), as sdfc_displacement spells it, with x, y and z
// clamped as turn_angle clamps them: frequency 1000 at x = 1e36 overflowed to sin(inf) = NaN (issue
// 26). Any phase gives a sine in [-1, 1], so the offset stays within |a|, the bound spec/nodes.md
// gives.
template <typename T> T displacement(V3<T> p, T a, T f) {
  T limit = turn_limit(f);
  V3<T> q(clamp_(p.x, -limit, limit), clamp_(p.y, -limit, limit), clamp_(p.z, -limit, limit));
  return a * (sin_(f * q.x) * sin_(f * q.y) * sin_(f * q.z));
}

struct DisplaceBody {
  template <typename T> static auto from_child(const Args<T>& a) {
    return [amplitude = a.f("amplitude"), frequency = a.f("frequency")](V3<T> p, T d) { return d + displacement(p, amplitude, frequency); };
  }
};

Task<std::string> emit_displace(KindEmitter& w, std::string p) {
  std::string a = w.arg("amplitude"), f = w.arg("frequency");
  std::string d = co_await w.child(0, p);
  w.use_helper("sdfc_displacement");
  co_return w.dist(d + " + sdfc_displacement(" + p + ", " + a + ", " + f + ")");
}

// Three sines of f q, each a few ulp of its argument off in float plus the GPU's own error (taken as
// a rotation's, 2^-11), times |a|.
void displace_tolerance(ToleranceSite& s, std::size_t) {
  double a = std::fabs(s.args->f("amplitude")), f = std::fabs(s.args->f("frequency"));
  s.extra = 3.0 * a * (std::ldexp(1.0, -11) + 4.0 * ToleranceSite::kUlp * (1.0 + f * s.mq));
  s.sens = 3.0 * (1.0 + f * s.mq);
  s.branch(0, s.q);
  s.maps_point = false;
}

// displace: child + a sin(f x) sin(f y) sin(f z); the offset's gradient is a f times a vector of
// norm at most 1 (its squared norm is c1^2 s2^2 s3^2 + s1^2 (c2^2 s3^2 + s2^2 c3^2) <= c1^2 + s1^2).
double displace_lipschitz(const BoundsInput& in, double children) {
  return children + in.args[0][0].abs_max() * in.args[1][0].abs_max();
}

// child + offset with |offset| <= |amplitude|: the box grows by |amplitude| / growth.
Bounds displace_bounds(const BoundsInput& in) {
  const Bounds& c = in.kids[0];
  double a = in.args[0][0].abs_max();
  if (a == 0 || c.empty) return c;
  return c.inflated(a / c.growth);
}

}  // namespace

SDFC_KIND(Displace, "displace", 42);
template <> NodeKind define_kind<KindId::Displace>() {
  NodeKind k{KindId::Displace, "displace", Category::DistanceOffset, "ripples the child's surface by a product of sines",
             "child(p) + amplitude * sin(frequency * p.x) * sin(frequency * p.y) * sin(frequency * p.z)", Exactness::Scaled,
             "the child's distance moved by at most |amplitude|",
             {flt("amplitude", Range{-1e3, 1e3}, "height of the ripples, in scene units"),
              flt("frequency", Range{0.0, 1e3}, "ripples per 2 pi units along each axis"), child()}};
  k.lipschitz_rule = displace_lipschitz;
  k.lipschitz_doc = "children's + |amplitude| × frequency";
  k.bounds = displace_bounds;
  k.bounds_doc = "the child's box grown by |amplitude| / growth";
  k.tolerance = displace_tolerance;
  k.cpu = cpu_body<DisplaceBody>(Form::Map);
  k.glsl = glsl_emit(emit_displace, {{"sdfc_displacement", {}, R"(// The point clamped as sdfc_turn_angle clamps x, once for the three sines.
float sdfc_displacement(vec3 p, float a, float f) {
  float limit = 1.7014117e38 / max(abs(f), 0.5);
  vec3 q = clamp(p, -limit, limit);
  return a * (sin(f * q.x) * sin(f * q.y) * sin(f * q.z));
})"}});
  return k;
}

// ---- twist and bend
namespace {

// twist and bend (spec/nodes.md): the point's (a, b) plane first pulled in to the disc of `radius`
// (`excess`: by how much, added to the child's value), then turned by -rate * t degrees, t the
// coordinate `t` of the pulled point: the child's slice at t turns by +rate * t. As sdfc_twist and
// sdfc_bend spell it.
template <typename T> V3<T> turned(V3<T> p, int a, int b, int t, T rate, T radius, T& excess) {
  T r = sdf_length(V2<T>(p[a], p[b]));
  excess = max_(r - radius, T(0));
  if (r > radius) {
    T f = radius / r;
    p[a] = p[a] * f;
    p[b] = p[b] * f;
  }
  T angle = turn_angle(rate * lit<T>(0.017453292519943295), p[t]);
  T c = cos_(angle), s = sin_(angle);
  V3<T> q = p;
  q[a] = c * p[a] + s * p[b];
  q[b] = c * p[b] - s * p[a];
  return q;
}
// twist: about the y axis, the xz plane turning with y; bend: about the z axis, the xy plane
// turning with x.
template <typename T> V3<T> twisted(V3<T> p, T rate, T radius, T& excess) { return turned(p, 0, 2, 1, rate, radius, excess); }
template <typename T> V3<T> bent(V3<T> p, T rate, T radius, T& excess) { return turned(p, 0, 1, 0, rate, radius, excess); }

template <bool kTwist> struct TurnBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    return [rate = a.f("rate"), radius = a.f("radius")](V3<T> x, T& excess) {
      return kTwist ? twisted(x, rate, radius, excess) : bent(x, rate, radius, excess);
    };
  }
  // Saturated: a point past the largest float from the axis is pulled in by about that much.
  template <typename T> static auto from_child(const Args<T>&) {
    return [](V3<T>, T excess, T d) { return saturate(d + excess); };
  }
};

// The turned point and, in .w, how far it was pulled in to the radius (added to the value).
Task<std::string> emit_turn(KindEmitter& w, std::string p, const char* helper) {
  std::string t = w.fresh("t");
  w.statement("vec4 " + t + " = " + w.call(helper, p) + ";");
  std::string d = co_await w.child(0, w.point(t + ".xyz"));
  co_return w.dist(glsl_saturated(d + " + " + t + ".w"));
}
Task<std::string> emit_twist(KindEmitter& w, std::string p) { co_return co_await emit_turn(w, p, "sdfc_twist"); }
Task<std::string> emit_bend(KindEmitter& w, std::string p) { co_return co_await emit_turn(w, p, "sdfc_bend"); }

// The point turned by an angle computed per point: float's sin and cos of it are off by the GPU's
// own error (taken as a rotation's, 2^-11) plus a few ulp of the angle, and the turned point by that
// times its distance from the axis. Counted in the node's magnitude, so that it is both its own
// rounding (times its Lipschitz bound) and how far it moves the child's point.
template <bool kTwist> void turn_tolerance(ToleranceSite& s, std::size_t) {
  const double rate = s.args->f("rate"), radius = s.args->f("radius");
  double excess = 0.0;
  const V3d to = kTwist ? twisted(s.q, rate, radius, excess) : bent(s.q, rate, radius, excess);
  const double angle = std::fabs(rate * 0.017453292519943295) * s.mq;
  // From the radius out the point is pulled onto the disc's rim (radius 0: onto the axis), where a
  // neighbour p + delta that moves it radially reaches the child at the same point: as after a fold,
  // no neighbour shows the other side of a cell border below (the eval fuzzer: a twist of radius 0
  // over a repeat_finite of even counts, whose child sees the axis, a border, only).
  s.collapses = std::hypot(s.q.x, kTwist ? s.q.z : s.q.y) >= radius;
  const double u = ToleranceSite::kUlp;
  s.m = 1.0 + s.mq + s.c + (1.0 + s.mq) * (std::ldexp(1.0, -11) + 8.0 * u * (1.0 + angle)) / (8.0 * u);
  s.sens = 3.0 * (1.0 + angle);
  s.child_orient |= 8;
  s.branch(0, to);
}

// twist and bend: child(T(c(p))) + max(r - radius, 0), c pulling the plane onto the disc (1-Lipschitz,
// a projection onto a convex set), T turning it by k t (k = rate in radians per unit). T's Jacobian is
// a rotation times I + k w e_t^T with |w| the plane's radius, at most `radius` after c: its norm is at
// most 1 + k radius. The excess adds at most 1.
double turn_lipschitz(const BoundsInput& in, double children) {
  const double k = in.args[0][0].abs_max() * 0.017453292519943295, r = in.args[1][0].abs_max();
  return children * (1.0 + k * r) + 1.0;
}

// twist and bend keep the distance from their axis and the coordinate along it, so a child whose box
// lies within the cylinder of its corners' radius R_c keeps to that cylinder: for points within
// `radius` the turned point is as far from the cylinder as the point; past `radius` the value is
// the pulled-in point's plus the pull, and growth <= 1 (triangle inequality). The box is the square
// around the cylinder, the axis's range the child's. A child reaching past `radius` (or unbounded
// across the axis) gets an unbounded plane: the value there depends on the child inside.
Bounds turn_bounds(const BoundsInput& in, int a, int b, int axis) {
  const Bounds& c = in.kids[0];
  if (c.empty) return c;
  Bounds out = Bounds::unbounded();
  out.growth = c.growth;
  out.lo[axis] = c.lo[axis];
  out.hi[axis] = c.hi[axis];
  const double ra = std::max(std::fabs(c.lo[a]), std::fabs(c.hi[a])), rb = std::max(std::fabs(c.lo[b]), std::fabs(c.hi[b]));
  const double rc = std::sqrt(ra * ra + rb * rb);
  const double radius = in.args[1][0].lo;  // the smallest radius the param can take
  if (std::isfinite(rc) && rc <= radius) {
    out.lo[a] = out.lo[b] = -rc;
    out.hi[a] = out.hi[b] = rc;
  }
  return out;
}

// The turn's gradient grows with the distance from its axis, so the point is first pulled in to
// `radius`, which bounds it (turn_lipschitz).
const char* const kTurnNote =
    "the child's distance, scaled by up to its factor, within radius of the axis; past it, the value there plus the way out";
const Range kTurnRate{-3600.0, 3600.0};

// The plane's pull onto the disc and the turn, which twist and bend share (listed with twist, whose
// id comes first: a helper is written once): q pulled in to radius r (z: by how much), and q turned
// by -a radians.
const HelperSource kPullIn{"sdfc_pull_in", {"sdfc_length"}, R"(// q pulled in to the disc of radius r; z: by how much.
vec3 sdfc_pull_in(vec2 q, float r) {
  float l = sdfc_length(q);
  float w = max(l - r, 0.0);
  if (l > r) {
    float f = r / l;
    q.x = q.x * f;
    q.y = q.y * f;
  }
  return vec3(q, w);
})"};
const HelperSource kTurned{"sdfc_turned", {}, R"(vec2 sdfc_turned(vec2 q, float a) {
  float c = cos(a);
  float s = sin(a);
  return vec2(c * q.x + s * q.y, c * q.y - s * q.x);
})"};

NodeKind turn_kind(NodeKind k, BoundsRule bounds, GlslBody glsl, ToleranceHook tolerance, CpuBody cpu) {
  k.lipschitz_rule = turn_lipschitz;
  k.lipschitz_doc = "children's × (1 + k × radius) + 1, k = |rate| in radians per unit";
  k.bounds = bounds;
  k.tolerance = tolerance;
  k.cpu = std::move(cpu);
  k.glsl = std::move(glsl);
  return k;
}

}  // namespace

SDFC_KIND(Twist, "twist", 44);
template <> NodeKind define_kind<KindId::Twist>() {
  NodeKind k = turn_kind(
      {KindId::Twist, "twist", Category::Transform, "twists the child about the y axis: its slice at height y turned by rate * y degrees",
       "q = p with p.xz pulled onto the disc of radius; a = rate * q.y degrees; child(rotate q.xz by -a) + max(length(p.xz) - radius, 0)",
       Exactness::Scaled, kTurnNote,
       {flt("rate", kTurnRate, "degrees of turn per unit of y (x towards z)"),
        flt("radius", kNonNegative, "how far from the y axis the twist reaches: make it the child's extent"), child()}},
      [](const BoundsInput& in) { return turn_bounds(in, 0, 2, 1); },
      glsl_emit(emit_twist, {kPullIn, kTurned, {"sdfc_twist", {"sdfc_pull_in", "sdfc_turned", "sdfc_turn_angle"},
                                                R"(// p.xz pulled in to the disc of radius r (w: by how much), then turned by -rate * y degrees.
vec4 sdfc_twist(vec3 p, float rate, float r) {
  vec3 q = sdfc_pull_in(p.xz, r);
  vec2 t = sdfc_turned(q.xy, sdfc_turn_angle(rate * 0.0174532924, p.y));
  return vec4(t.x, p.y, t.y, q.z);
})"}}),
      turn_tolerance<true>, cpu_body<TurnBody<true>>(Form::Map));
  k.bounds_doc = "xz: the child's xz radius when within radius, else unbounded; y: the child's";
  return k;
}

SDFC_KIND(Bend, "bend", 45);
template <> NodeKind define_kind<KindId::Bend>() {
  NodeKind k = turn_kind(
      {KindId::Bend, "bend", Category::Transform, "bends the child about the z axis: its slice at x turned by rate * x degrees",
       "q = p with p.xy pulled onto the disc of radius; a = rate * q.x degrees; child(rotate q.xy by -a) + max(length(p.xy) - radius, 0)",
       Exactness::Scaled, kTurnNote,
       {flt("rate", kTurnRate, "degrees of turn per unit of x (x towards y)"),
        flt("radius", kNonNegative, "how far from the z axis the bend reaches: make it the child's extent"), child()}},
      [](const BoundsInput& in) { return turn_bounds(in, 0, 1, 2); },
      glsl_emit(emit_bend, {{"sdfc_bend", {"sdfc_pull_in", "sdfc_turned", "sdfc_turn_angle"},
                                               R"(// p.xy pulled in to the disc of radius r (w: by how much), then turned by -rate * x degrees.
vec4 sdfc_bend(vec3 p, float rate, float r) {
  vec3 q = sdfc_pull_in(p.xy, r);
  return vec4(sdfc_turned(q.xy, sdfc_turn_angle(rate * 0.0174532924, q.x)), p.z, q.z);
})"}}),
      turn_tolerance<false>, cpu_body<TurnBody<false>>(Form::Map));
  k.bounds_doc = "xy: the child's xy radius when within radius, else unbounded; z: the child's";
  return k;
}

}  // namespace sdfc
