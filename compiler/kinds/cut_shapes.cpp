// Balls cut flat, bowls and cones of a ball (exact distances are Quilez's, "Distance functions",
// iquilezles.org, in sdfc's spelling: lengths through sdf_length, finite at zero sizes).
#include <array>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using cpu::V2;
using cpu::V3;
using namespace cpu;

// ---- cut_sphere
namespace {

// The ball below y = h, in the (rho, y) half-plane with the rim at (w, h): above the plane and over
// the disc, the disc; inside the ball and below the plane, the nearer of sphere and plane; else the
// sphere where the point's ray from the centre passes below the rim, the rim where it passes above.
template <typename T> T cut_sphere(V3<T> p, T r, T h) {
  T rho = sdf_length(V2<T>(p.x, p.z));
  T w = sqrt_(max_(r * r - h * h, T(0)));
  T l = sdf_length(V2<T>(rho, p.y));
  if (p.y > h && rho <= w) return p.y - h;
  if (p.y <= h && l <= r) return max_(l - r, p.y - h);
  if (h * rho - w * p.y >= T(0)) return l - r;
  return sdf_length(V2<T>(rho - w, p.y - h));
}
struct CutSphereBody {
  static constexpr std::array<const char*, 2> fields{"radius", "cut_height"};
  template <typename T> static constexpr auto fn = &cut_sphere<T>;
};

}  // namespace

SDFC_KIND(CutSphere, "cut_sphere", 33);
template <> NodeKind define_kind<KindId::CutSphere>() {
  NodeKind k{KindId::CutSphere, "cut_sphere", Category::Primitive, "a ball cut flat: the part below y = cut_height",
               "the nearest of the spherical part, the flat disc and their rim, in the (length(p.xz), p.y) half-plane",
               Exactness::Exact, "",
               {flt("radius", kNonNegative, "radius of the ball"),
                flt("cut_height", kAny, "height of the cut; -radius leaves nothing, radius the whole ball")}};
  k.limits = {{"cut_height", {"radius"}, true}};
  k.bounds = bounds_rules::sphere;
  k.bounds_doc = "the ball's: [-radius, radius]^3";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<CutSphereBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_cut_sphere", {{"sdfc_cut_sphere", {"sdfc_length"}, R"(// The ball below y = h; the rim is at (w, h) in the (length(p.xz), p.y) half-plane.
float sdfc_cut_sphere(vec3 p, float r, float h) {
  float rho = sdfc_length(p.xz);
  float w = sqrt(max(r * r - h * h, 0.0));
  float l = sdfc_length(vec2(rho, p.y));
  if (p.y > h && rho <= w) return p.y - h;
  if (p.y <= h && l <= r) return max(l - r, p.y - h);
  if (h * rho - w * p.y >= 0.0) return l - r;
  return sdfc_length(vec2(rho - w, p.y - h));
})"}});
  return k;
}

// ---- cut_hollow_sphere
namespace {

template <typename T> T cut_hollow_sphere(V3<T> p, T r, T h, T t) {
  T rho = sdf_length(V2<T>(p.x, p.z));
  T w = sqrt_(max_(r * r - h * h, T(0)));
  T d = h * rho < w * p.y ? sdf_length(V2<T>(rho - w, p.y - h)) : abs_(sdf_length(V2<T>(rho, p.y)) - r);
  return d - t;
}
struct CutHollowSphereBody {
  static constexpr std::array<const char*, 3> fields{"radius", "cut_height", "thickness"};
  template <typename T> static constexpr auto fn = &cut_hollow_sphere<T>;
};

// A spherical shell of radius r, thickness t: within the ball of radius r + t.
Bounds cut_hollow_sphere_bounds(const BoundsInput& in) {
  double r = size_of(in, 0) + size_of(in, 2);
  return Bounds::centred(r, r, r);
}

}  // namespace

SDFC_KIND(CutHollowSphere, "cut_hollow_sphere", 34);
template <> NodeKind define_kind<KindId::CutHollowSphere>() {
  NodeKind k{KindId::CutHollowSphere, "cut_hollow_sphere", Category::Primitive,
               "a bowl: the part of a spherical shell below y = cut_height",
               "(above the rim's cone: the distance to the rim; else abs(length(p) - radius)) - thickness",
               Exactness::Bound, "exact outside; inside, a bound (exact while the thickness is small against radius and rim)",
               {flt("radius", kNonNegative, "radius of the shell's middle surface"),
                flt("cut_height", kAny, "height of the rim"),
                flt("thickness", kNonNegative, "half the shell's thickness")}};
  k.limits = {{"cut_height", {"radius"}, true}};
  k.bounds = cut_hollow_sphere_bounds;
  k.bounds_doc = "[-(radius + thickness), radius + thickness]^3";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<CutHollowSphereBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_cut_hollow_sphere", {{"sdfc_cut_hollow_sphere", {"sdfc_length"}, R"(float sdfc_cut_hollow_sphere(vec3 p, float r, float h, float t) {
  float rho = sdfc_length(p.xz);
  float w = sqrt(max(r * r - h * h, 0.0));
  float d = h * rho < w * p.y ? sdfc_length(vec2(rho - w, p.y - h)) : abs(sdfc_length(vec2(rho, p.y)) - r);
  return d - t;
})"}});
  return k;
}

// ---- solid_angle
namespace {

// Apex at the origin, axis +y, c = (sin, cos) of the half angle: the ball's distance, or the signed
// distance to the side segment from the apex to the rim, whichever is larger. A point on the side's
// line counts as inside (c.y q.x - c.x q.y <= 0), where its segment distance is 0 unless it is past
// the rim.
template <typename T> T solid_angle(V3<T> p, T r, V3<T> sc) {
  V2<T> c(sc.x, sc.y);
  V2<T> q(sdf_length(V2<T>(p.x, p.z)), p.y);
  T l = sdf_length(q) - r;
  T m = sdf_length(q - c * clamp(dot(q, c), T(0), r));
  return max_(l, m * (c.y * q.x - c.x * q.y > T(0) ? T(1) : T(-1)));
}
struct SolidAngleBody {
  static constexpr std::array<const char*, 2> fields{"radius", "angle"};
  template <typename T> static constexpr auto fn = &solid_angle<T>;
};

}  // namespace

SDFC_KIND(SolidAngle, "solid_angle", 38);
template <> NodeKind define_kind<KindId::SolidAngle>() {
  NodeKind k{KindId::SolidAngle, "solid_angle", Category::Primitive,
               "a ball's cone-shaped sector: apex at the origin, axis +y, angle degrees from the axis",
               "max(length(p) - radius, the signed distance to the cone's side segment)", Exactness::Exact, "",
               {flt("radius", kNonNegative, "radius of the ball"),
                aperture("angle", "the cone's half angle in degrees (over 90: more than a hemisphere)")}};
  k.bounds = bounds_rules::sphere;
  k.bounds_doc = "the ball's: [-radius, radius]^3";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<SolidAngleBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_solid_angle", {{"sdfc_solid_angle", {"sdfc_length"}, R"(// Apex at the origin, axis +y, sc: sin and cos of the half angle; the side's line counts as inside.
float sdfc_solid_angle(vec3 p, float r, vec3 sc) {
  vec2 c = sc.xy;
  vec2 q = vec2(sdfc_length(p.xz), p.y);
  float l = sdfc_length(q) - r;
  float m = sdfc_length(q - c * clamp(dot(q, c), 0.0, r));
  return max(l, m * (c.y * q.x - c.x * q.y > 0.0 ? 1.0 : -1.0));
})"}});
  return k;
}

}  // namespace sdfc
