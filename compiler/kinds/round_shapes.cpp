// Links, round cones, capped tori and cylinders (exact distances are Quilez's, "Distance
// functions", iquilezles.org, in sdfc's spelling: lengths through sdf_length, finite at zero sizes).
#include <array>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using cpu::V2;
using cpu::V3;
using namespace cpu;

// ---- link
namespace {

template <typename T> T link(V3<T> p, T le, T r1, T r2) {
  V2<T> q(p.x, max_(abs_(p.y) - le, T(0)));
  return sdf_length(V2<T>(sdf_length(q) - r1, p.z)) - r2;
}
struct LinkBody {
  static constexpr std::array<const char*, 3> fields{"half_length", "major_radius", "minor_radius"};
  template <typename T> static constexpr auto fn = &link<T>;
};

// The link: two half rings of radius major joined by straight sides of length 2 half_length, in xy.
Bounds link_bounds(const BoundsInput& in) {
  double le = size_of(in, 0), r1 = size_of(in, 1), r2 = size_of(in, 2);
  return Bounds::centred(r1 + r2, le + r1 + r2, r2);
}

}  // namespace

SDFC_KIND(Link, "link", 30);
template <> NodeKind define_kind<KindId::Link>() {
  NodeKind k{KindId::Link, "link", Category::Primitive, "a chain link in the xy plane, elongated along y",
               "q = (p.x, max(abs(p.y) - half_length, 0), p.z); length(vec2(length(q.xy) - major_radius, q.z)) - minor_radius",
               Exactness::Exact,
               "inside, a bound where minor_radius > major_radius (the tube crosses the axis)",
               {flt("half_length", kNonNegative, "half the length of the straight sides"),
                flt("major_radius", kNonNegative, "radius of the centre line's half circles"),
                flt("minor_radius", kNonNegative, "radius of the wire")}};
  k.bounds = link_bounds;
  k.bounds_doc = "x: major + minor; y: half_length + major + minor; z: minor";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<LinkBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_link", {{"sdfc_link", {"sdfc_length"}, R"(float sdfc_link(vec3 p, float le, float r1, float r2) {
  vec2 q = vec2(p.x, max(abs(p.y) - le, 0.0));
  return sdfc_length(vec2(sdfc_length(q) - r1, p.z)) - r2;
})"}});
  return k;
}

// ---- round_cone
namespace {

// Balls r1 at y = -h and r2 at y = +h; in the (length(p.xz), y + h) half-plane the side is tangent
// to both circles with unit normal (a, b), b = (r1 - r2) / (2h). Where one ball holds the other
// (|r1 - r2| >= 2h, 2h = 0 included) the hull is the larger ball, which the nearer of the two is.
template <typename T> T round_cone(V3<T> p, T r1, T r2, T h) {
  T height = T(2) * h;
  V2<T> q(sdf_length(V2<T>(p.x, p.z)), p.y + h);
  T d1 = sdf_length(q) - r1;
  T d2 = sdf_length(V2<T>(q.x, q.y - height)) - r2;
  if (!(height > abs_(r1 - r2))) return min_(d1, d2);
  T b = (r1 - r2) / height;
  T a = sqrt_(T(1) - b * b);
  T k = dot(q, V2<T>(-b, a));
  if (k < T(0)) return d1;
  if (k > a * height) return d2;
  return dot(q, V2<T>(a, b)) - r1;
}
struct RoundConeBody {
  static constexpr std::array<const char*, 3> fields{"bottom_radius", "top_radius", "half_height"};
  template <typename T> static constexpr auto fn = &round_cone<T>;
};

// The hull of its two balls: bottom_radius at y = -half_height, top_radius at y = +half_height.
// Either ball may reach past the other's far side (a top ball larger than 2 half_height plus the
// bottom one's radius: found by the random graphs), so both ends take the farther ball. Sizes from
// params: each end takes its extreme over the params' ranges (the smallest half height included).
Bounds round_cone_bounds(const BoundsInput& in) {
  double r1 = size_of(in, 0), r2 = size_of(in, 1), r = std::max(r1, r2);
  double h_hi = size_of(in, 2), h_lo = std::max(0.0, in.args[2][0].lo);
  Bounds b = Bounds::centred(r, 0, r);
  b.lo[1] = std::min(-h_hi - r1, h_lo - r2);
  b.hi[1] = std::max(h_hi + r2, -h_lo + r1);
  return b;
}

}  // namespace

SDFC_KIND(RoundCone, "round_cone", 31);
template <> NodeKind define_kind<KindId::RoundCone>() {
  NodeKind k{KindId::RoundCone, "round_cone", Category::Primitive,
               "the hull of two balls on the y axis: bottom_radius at y = -half_height, top_radius at +half_height",
               "the nearest of the two balls and the cone tangent to both (one ball holding the other: the larger ball)",
               Exactness::Exact, "",
               {flt("bottom_radius", kNonNegative, "radius of the ball at y = -half_height"),
                flt("top_radius", kNonNegative, "radius of the ball at y = +half_height"),
                flt("half_height", kNonNegative, "half the distance between the balls' centres")}};
  k.bounds = round_cone_bounds;
  k.bounds_doc = "xz: the larger radius; y: the two balls' hull";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<RoundConeBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_round_cone", {{"sdfc_round_cone", {"sdfc_length"}, R"(// Balls r1 at y = -h and r2 at y = +h and the cone tangent to both; one holding the other: the larger.
float sdfc_round_cone(vec3 p, float r1, float r2, float h) {
  float height = 2.0 * h;
  vec2 q = vec2(sdfc_length(p.xz), p.y + h);
  float d1 = sdfc_length(q) - r1;
  float d2 = sdfc_length(vec2(q.x, q.y - height)) - r2;
  if (!(height > abs(r1 - r2))) return min(d1, d2);
  float b = (r1 - r2) / height;
  float a = sqrt(1.0 - b * b);
  float k = dot(q, vec2(-b, a));
  if (k < 0.0) return d1;
  if (k > a * height) return d2;
  return dot(q, vec2(a, b)) - r1;
})"}});
  return k;
}

// ---- capped_torus
namespace {

// sc = (sin, cos) of the half arc. Past the arc's end (sin(angle of p.xz from +z - the half arc) > 0)
// the nearest centre point is the end, R sc; within it, the ring. No |p|^2 + R^2 - 2 R k: that
// difference cancels near the centre line.
template <typename T> T capped_torus(V3<T> p, T R, T r, V3<T> sc) {
  T x = abs_(p.x);
  if (sc.y * x > sc.x * p.z) return sdf_length(V3<T>(x - R * sc.x, p.y, p.z - R * sc.y)) - r;
  return sdf_length(V2<T>(sdf_length(V2<T>(x, p.z)) - R, p.y)) - r;
}
struct CappedTorusBody {
  static constexpr std::array<const char*, 3> fields{"major_radius", "minor_radius", "angle"};
  template <typename T> static constexpr auto fn = &capped_torus<T>;
};

}  // namespace

SDFC_KIND(CappedTorus, "capped_torus", 32);
template <> NodeKind define_kind<KindId::CappedTorus>() {
  NodeKind k{KindId::CappedTorus, "capped_torus", Category::Primitive,
               "an arc of a ring around the y axis, centred on +z, spanning angle degrees to either side",
               "within the arc: length(vec2(length(p.xz) - major_radius, p.y)) - minor_radius; past it: the distance "
               "to the arc's end minus minor_radius",
               Exactness::Exact,
               "inside, a bound where minor_radius > major_radius (the tube crosses the axis)",
               {flt("major_radius", kNonNegative, "radius of the centre circle"),
                flt("minor_radius", kNonNegative, "radius of the tube"),
                aperture("angle", "half the arc, in degrees from +z (179: nearly the whole ring)")}};
  k.bounds = bounds_rules::torus;
  k.bounds_doc = "the whole ring's: xz: major + minor; y: minor";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<CappedTorusBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_capped_torus", {{"sdfc_capped_torus", {"sdfc_length"}, R"(// sc: sin and cos of the half arc. Past the arc's end, the distance to the end of its centre line.
float sdfc_capped_torus(vec3 p, float R, float r, vec3 sc) {
  float x = abs(p.x);
  if (sc.y * x > sc.x * p.z) return sdfc_length(vec3(x - R * sc.x, p.y, p.z - R * sc.y)) - r;
  return sdfc_length(vec2(sdfc_length(vec2(x, p.z)) - R, p.y)) - r;
})"}});
  return k;
}

// ---- rounded_cylinder
namespace {

template <typename T> T rounded_cylinder(V3<T> p, T h, T r, T rr) {
  return capped(V2<T>(sdf_length(V2<T>(p.x, p.z)) - r + rr, abs_(p.y) - h + rr)) - rr;
}
struct RoundedCylinderBody {
  static constexpr std::array<const char*, 3> fields{"half_height", "radius", "rounding"};
  template <typename T> static constexpr auto fn = &rounded_cylinder<T>;
};

}  // namespace

SDFC_KIND(RoundedCylinder, "rounded_cylinder", 37);
template <> NodeKind define_kind<KindId::RoundedCylinder>() {
  NodeKind k{KindId::RoundedCylinder, "rounded_cylinder", Category::Primitive,
               "a cylinder along the y axis with rounded rims",
               "d = vec2(length(p.xz) - radius + rounding, abs(p.y) - half_height + rounding); "
               "min(max(d.x,d.y),0) + length(max(d,0)) - rounding",
               Exactness::Exact, "",
               {flt("half_height", kNonNegative, "half the height, rounding included"),
                flt("radius", kNonNegative, "radius, rounding included"),
                flt("rounding", kNonNegative, "radius of the rims, at most the radius and the half height")}};
  k.limits = {{"rounding", {"radius", "half_height"}}};
  k.bounds = bounds_rules::capped_cylinder;
  k.bounds_doc = "xz: radius; y: half_height";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<RoundedCylinderBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_rounded_cylinder", {{"sdfc_rounded_cylinder", {"sdfc_capped"}, R"(float sdfc_rounded_cylinder(vec3 p, float h, float r, float rr) {
  return sdfc_capped(vec2(sdfc_length(p.xz) - r + rr, abs(p.y) - h + rr)) - rr;
})"}});
  return k;
}

// ---- infinite_cylinder
namespace {

template <typename T> T infinite_cylinder(V3<T> p, T r) { return sdf_length(V2<T>(p.x, p.z)) - r; }
struct InfiniteCylinderBody {
  static constexpr std::array<const char*, 1> fields{"radius"};
  template <typename T> static constexpr auto fn = &infinite_cylinder<T>;
};

// Unbounded along its axis (y).
Bounds infinite_cylinder_bounds(const BoundsInput& in) {
  double r = size_of(in, 0);
  Bounds b = Bounds::centred(r, 0, r);
  b.lo[1] = -kInf;
  b.hi[1] = kInf;
  return b;
}

}  // namespace

SDFC_KIND(InfiniteCylinder, "infinite_cylinder", 39);
template <> NodeKind define_kind<KindId::InfiniteCylinder>() {
  NodeKind k{KindId::InfiniteCylinder, "infinite_cylinder", Category::Primitive, "an endless cylinder along the y axis",
               "length(p.xz) - radius", Exactness::Exact, "", {flt("radius", kNonNegative, "radius")}};
  k.bounds = infinite_cylinder_bounds;
  k.bounds_doc = "xz: radius; unbounded along y";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<InfiniteCylinderBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_infinite_cylinder", {{"sdfc_infinite_cylinder", {"sdfc_length"}, R"(float sdfc_infinite_cylinder(vec3 p, float r) {
  return sdfc_length(p.xz) - r;
})"}});
  return k;
}

}  // namespace sdfc
