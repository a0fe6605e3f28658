// The first primitives: centred at the origin (place them with translate and rotate), y each
// shape's axis. Each kind's CPU body and its GLSL twin side by side, operation for operation.
#include <array>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using cpu::V2;
using cpu::V3;
using namespace cpu;

// ---- sphere
namespace {

template <typename T> T sphere(V3<T> p, T r) { return sdf_length(p) - r; }
struct SphereBody {
  static constexpr std::array<const char*, 1> fields{"radius"};
  template <typename T> static constexpr auto fn = &sphere<T>;
};

}  // namespace

SDFC_KIND(Sphere, "sphere", 0);
template <> NodeKind define_kind<KindId::Sphere>() {
  NodeKind k{KindId::Sphere, "sphere", Category::Primitive, "a ball", "length(p) - radius",
               Exactness::Exact, "", {flt("radius", kNonNegative, "radius")}};
  k.bounds = bounds_rules::sphere;
  k.bounds_doc = "[-r, r]^3 (r: the radius's maximum)";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<SphereBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_sphere", {{"sdfc_sphere", {"sdfc_length"}, R"(float sdfc_sphere(vec3 p, float r) {
  return sdfc_length(p) - r;
})"}});
  return k;
}

// ---- box
namespace {

template <typename T> T box(V3<T> p, V3<T> b) {
  V3<T> q = vabs(p) - b;
  return sdf_length(vmax(q, T(0))) + min_(max_(q.x, max_(q.y, q.z)), T(0));
}
struct BoxBody {
  static constexpr std::array<const char*, 1> fields{"half_size"};
  template <typename T> static constexpr auto fn = &box<T>;
};

}  // namespace

SDFC_KIND(Box, "box", 1);
template <> NodeKind define_kind<KindId::Box>() {
  NodeKind k{KindId::Box, "box", Category::Primitive, "an axis-aligned box",
               "q = abs(p) - half_size; length(max(q,0)) + min(max(q.x,q.y,q.z),0)", Exactness::Exact, "",
               {vec("half_size", kNonNegative, "half the edge lengths")}};
  k.bounds = bounds_rules::box;
  k.bounds_doc = "[-half_size, half_size]";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<BoxBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_box", {{"sdfc_box", {"sdfc_length"}, R"(float sdfc_box(vec3 p, vec3 b) {
  vec3 q = abs(p) - b;
  return sdfc_length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
})"}});
  return k;
}

// ---- round_box
namespace {

template <typename T> T round_box(V3<T> p, V3<T> b, T r) {
  V3<T> q = vabs(p) - b + V3<T>(r);
  return sdf_length(vmax(q, T(0))) + min_(max_(q.x, max_(q.y, q.z)), T(0)) - r;
}
struct RoundBoxBody {
  static constexpr std::array<const char*, 2> fields{"half_size", "radius"};
  template <typename T> static constexpr auto fn = &round_box<T>;
};

}  // namespace

SDFC_KIND(RoundBox, "round_box", 2);
template <> NodeKind define_kind<KindId::RoundBox>() {
  NodeKind k{KindId::RoundBox, "round_box", Category::Primitive, "a box with rounded edges",
               "q = abs(p) - half_size + radius; length(max(q,0)) + min(max(q.x,q.y,q.z),0) - radius",
               Exactness::Exact, "",
               {vec("half_size", kNonNegative, "half the edge lengths, rounding included"),
                flt("radius", kNonNegative, "edge radius, at most the smallest half size")}};
  k.limits = {{"radius", {"half_size"}}};
  k.bounds = bounds_rules::box;
  k.bounds_doc = "[-half_size, half_size]";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<RoundBoxBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_round_box", {{"sdfc_round_box", {"sdfc_length"}, R"(float sdfc_round_box(vec3 p, vec3 b, float r) {
  vec3 q = abs(p) - b + vec3(r);
  return sdfc_length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0) - r;
})"}});
  return k;
}

// ---- torus
namespace {

template <typename T> T torus(V3<T> p, T major, T minor) {
  V2<T> q(sdf_length(V2<T>(p.x, p.z)) - major, p.y);
  return sdf_length(q) - minor;
}
struct TorusBody {
  static constexpr std::array<const char*, 2> fields{"major_radius", "minor_radius"};
  template <typename T> static constexpr auto fn = &torus<T>;
};

}  // namespace

SDFC_KIND(Torus, "torus", 3);
template <> NodeKind define_kind<KindId::Torus>() {
  NodeKind k{KindId::Torus, "torus", Category::Primitive, "a ring around the y axis",
               "length(vec2(length(p.xz) - major_radius, p.y)) - minor_radius", Exactness::Exact,
               "inside, a bound where minor_radius > major_radius (the tube crosses the axis)",
               {flt("major_radius", kNonNegative, "radius of the centre circle"),
                flt("minor_radius", kNonNegative, "radius of the tube")}};
  k.bounds = bounds_rules::torus;
  k.bounds_doc = "xz: major + minor; y: minor";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<TorusBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_torus", {{"sdfc_torus", {"sdfc_length"}, R"(float sdfc_torus(vec3 p, float major_radius, float minor_radius) {
  vec2 q = vec2(sdfc_length(p.xz) - major_radius, p.y);
  return sdfc_length(q) - minor_radius;
})"}});
  return k;
}

// ---- capsule
namespace {

template <typename T> T capsule(V3<T> p, V3<T> a, V3<T> b, T r) { return segment_distance(p, a, b) - r; }
struct CapsuleBody {
  static constexpr std::array<const char*, 3> fields{"a", "b", "radius"};
  template <typename T> static constexpr auto fn = &capsule<T>;
};

// The hull of both end points, grown by the radius.
Bounds capsule_bounds(const BoundsInput& in) {
  Bounds b;
  double r = size_of(in, 2);
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::min(in.args[0][a].lo, in.args[1][a].lo) - r;
    b.hi[a] = std::max(in.args[0][a].hi, in.args[1][a].hi) + r;
  }
  return b;
}

}  // namespace

SDFC_KIND(Capsule, "capsule", 4);
template <> NodeKind define_kind<KindId::Capsule>() {
  NodeKind k{KindId::Capsule, "capsule", Category::Primitive, "a segment from a to b, thickened",
               "h = clamp(dot(p-a,b-a)/dot(b-a,b-a),0,1); length(p-a-(b-a)*h) - radius (a == b: a sphere)",
               Exactness::Exact, "",
               {vec_opt("a", {0, -0.5, 0}, kAny, "first end point"),
                vec_opt("b", {0, 0.5, 0}, kAny, "second end point"),
                flt("radius", kNonNegative, "radius")}};
  k.bounds = capsule_bounds;
  k.bounds_doc = "the hull of a and b, grown by the radius";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<CapsuleBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_capsule", {{"sdfc_capsule", {"sdfc_segment_distance"}, R"(float sdfc_capsule(vec3 p, vec3 a, vec3 b, float r) {
  return sdfc_segment_distance(p, a, b) - r;
})"}});
  return k;
}

// ---- capped_cylinder
namespace {

template <typename T> T capped_cylinder(V3<T> p, T h, T r) {
  V2<T> d = V2<T>(sdf_length(V2<T>(p.x, p.z)), abs_(p.y)) - V2<T>(r, h);
  return min_(max_(d.x, d.y), T(0)) + sdf_length(vmax(d, T(0)));
}
struct CappedCylinderBody {
  static constexpr std::array<const char*, 2> fields{"half_height", "radius"};
  template <typename T> static constexpr auto fn = &capped_cylinder<T>;
};

}  // namespace

SDFC_KIND(CappedCylinder, "capped_cylinder", 5);
template <> NodeKind define_kind<KindId::CappedCylinder>() {
  NodeKind k{KindId::CappedCylinder, "capped_cylinder", Category::Primitive,
               "a cylinder along the y axis with flat caps",
               "d = abs(vec2(length(p.xz), p.y)) - vec2(radius, half_height); min(max(d.x,d.y),0) + length(max(d,0))",
               Exactness::Exact, "",
               {flt("half_height", kNonNegative, "half the height"), flt("radius", kNonNegative, "radius")}};
  k.bounds = bounds_rules::capped_cylinder;
  k.bounds_doc = "xz: radius; y: half_height";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<CappedCylinderBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_capped_cylinder", {{"sdfc_capped_cylinder", {"sdfc_length"}, R"(float sdfc_capped_cylinder(vec3 p, float half_height, float r) {
  vec2 d = abs(vec2(sdfc_length(p.xz), p.y)) - vec2(r, half_height);
  return min(max(d.x, d.y), 0.0) + sdfc_length(max(d, 0.0));
})"}});
  return k;
}

// ---- capped_cone
namespace {

template <typename T> T capped_cone(V3<T> p, T h, T r1, T r2) {
  V2<T> q(sdf_length(V2<T>(p.x, p.z)), p.y);
  V2<T> k1(r2, h);
  V2<T> k2(r2 - r1, T(2) * h);
  V2<T> ca(q.x - min_(q.x, q.y < T(0) ? r1 : r2), abs_(q.y) - h);
  // dot(k2, k2) underflows to 0 in float for a tiny cone (half_height 1.2e-38, equal radii): then
  // the cone is a point and the segment parameter is 0 (found by sdfc fuzz, seed 53).
  T kk = dot(k2, k2);
  V2<T> cb = q - k1 + k2 * (kk > T(0) ? clamp(dot(k1 - q, k2) / kk, T(0), T(1)) : T(0));
  T s = (cb.x < T(0) && ca.y < T(0)) ? T(-1) : T(1);
  // The smaller length, as sdf_length scales it: past 2^124 (or an overflowed inf) the squares are
  // taken again of the vectors times 2^-66.
  T dd = min_(dot(ca, ca), dot(cb, cb));
  if (dd < lit<T>(0x1p124)) return s * sqrt_(dd);
  V2<T> sa = ca * lit<T>(0x1p-66), sb = cb * lit<T>(0x1p-66);
  return s * min_(sqrt_(min_(dot(sa, sa), dot(sb, sb))) * lit<T>(0x1p66), largest<T>());  // as sdf_length past the largest float
}
struct CappedConeBody {
  static constexpr std::array<const char*, 3> fields{"half_height", "bottom_radius", "top_radius"};
  template <typename T> static constexpr auto fn = &capped_cone<T>;
};

Bounds capped_cone_bounds(const BoundsInput& in) {
  double h = size_of(in, 0), r = std::max(size_of(in, 1), size_of(in, 2));
  return Bounds::centred(r, h, r);
}

}  // namespace

SDFC_KIND(CappedCone, "capped_cone", 6);
template <> NodeKind define_kind<KindId::CappedCone>() {
  NodeKind k{KindId::CappedCone, "capped_cone", Category::Primitive,
               "a cone frustum along the y axis, bottom radius at y = -half_height",
               "Quilez's exact capped cone in the (length(p.xz), p.y) half-plane", Exactness::Exact, "",
               {flt("half_height", kPositive, "half the height"),
                flt("bottom_radius", kNonNegative, "radius at y = -half_height"),
                flt("top_radius", kNonNegative, "radius at y = +half_height")}};
  k.bounds = capped_cone_bounds;
  k.bounds_doc = "xz: the larger radius; y: half_height";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<CappedConeBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_capped_cone", {{"sdfc_capped_cone", {"sdfc_length"}, R"(float sdfc_capped_cone(vec3 p, float h, float r1, float r2) {
  vec2 q = vec2(sdfc_length(p.xz), p.y);
  vec2 k1 = vec2(r2, h);
  vec2 k2 = vec2(r2 - r1, 2.0 * h);
  vec2 ca = vec2(q.x - min(q.x, q.y < 0.0 ? r1 : r2), abs(q.y) - h);
  float kk = dot(k2, k2);  // 0 in float for a tiny point-like cone
  vec2 cb = q - k1 + k2 * (kk > 0.0 ? clamp(dot(k1 - q, k2) / kk, 0.0, 1.0) : 0.0);
  float s = (cb.x < 0.0 && ca.y < 0.0) ? -1.0 : 1.0;
  float dd = min(dot(ca, ca), dot(cb, cb));
  if (dd < 2.1267648e37) return s * sqrt(dd);
  vec2 sa = ca * 1.3552527e-20;  // past 2^124 (or inf), as sdfc_length: squares of the vectors times 2^-66
  vec2 sb = cb * 1.3552527e-20;
  return s * min(sqrt(min(dot(sa, sa), dot(sb, sb))) * 7.378698e19, 3.4028235e38);
})"}});
  return k;
}

// ---- ellipsoid
namespace {

// (|p/r| - 1) * min(r): a bound with Lipschitz constant 1, exact for spheres. (Quilez's sharper
// k0*(k0-1)/k1 was measured at gradient norms of 1.08 for radii 1:2 and 28 for 1:10 outside the
// surface, and unbounded near the centre, so it could overshoot a sphere tracer.)
// Written as length(p * (m / r)) - m, m = min(r), so no intermediate exceeds |p|: p / r overflows
// float for a radius of 1e-30 (found by sdfc fuzz, seed 6).
template <typename T> T ellipsoid(V3<T> p, V3<T> r) {
  T m = min_(r.x, min_(r.y, r.z));
  return sdf_length(p * (V3<T>(m) / r)) - m;
}
struct EllipsoidBody {
  static constexpr std::array<const char*, 1> fields{"radii"};
  template <typename T> static constexpr auto fn = &ellipsoid<T>;
};

// (|p/r| - 1) * min(r) grows more slowly than the distance to [-r, r]: with q = p / r, the distance
// to the box is at most max(r) times the distance from q to the unit cube, which is at most
// |q| - 1 (the cube contains the unit ball). So value >= min(r) / max(r) * distance.
Bounds ellipsoid_bounds(const BoundsInput& in) {
  Bounds b = Bounds::centred(size_of(in, 0, 0), size_of(in, 0, 1), size_of(in, 0, 2));
  double smallest = std::min({in.args[0][0].lo, in.args[0][1].lo, in.args[0][2].lo});
  double largest = std::max({b.hi[0], b.hi[1], b.hi[2]});
  b.growth = smallest > 0 && std::isfinite(largest) ? std::min(1.0, smallest / largest) : 0.0;
  if (!(b.growth > 0)) return Bounds::unbounded();
  return b;
}

}  // namespace

SDFC_KIND(Ellipsoid, "ellipsoid", 8);
template <> NodeKind define_kind<KindId::Ellipsoid>() {
  NodeKind k{KindId::Ellipsoid, "ellipsoid", Category::Primitive, "an axis-aligned ellipsoid",
               "(length(p/radii) - 1) * min(radii)",
               Exactness::Bound, "a bound with Lipschitz constant 1; exact for spheres (equal radii)",
               {vec("radii", kPositive, "semi-axes")}};
  k.bounds = ellipsoid_bounds;
  k.bounds_doc = "[-radii, radii], growth min(radii) / max(radii)";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<EllipsoidBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_ellipsoid", {{"sdfc_ellipsoid", {"sdfc_length"}, R"(// (|p/r| - 1) * min(r): a bound with Lipschitz constant 1 (exact for spheres), written so
// that nothing overflows for tiny radii.
float sdfc_ellipsoid(vec3 p, vec3 r) {
  float m = min(r.x, min(r.y, r.z));
  return sdfc_length(p * (vec3(m) / r)) - m;
})"}});
  return k;
}

// ---- octahedron
namespace {

// The plane sum is taken halved (mh = m / 2: every step scaled by a power of two, so the same bits
// doubled back), so that p.x + p.y + p.z does not overflow at coordinates up to the largest float
// (3e38 on each axis was inf, where the distance is 5.2e38 and so the largest float, but so was
// (2e38, 2e38, 0), whose distance 2.3e38 is a float; issue 26). 1.5 p < mh is 3 p < m, exactly.
template <typename T> T octahedron(V3<T> p, T s) {
  p = vabs(p);
  const T h = lit<T>(0.5);
  T mh = p.x * h + p.y * h + p.z * h - s * h;
  V3<T> q;
  if (lit<T>(1.5) * p.x < mh) q = p;
  else if (lit<T>(1.5) * p.y < mh) q = V3<T>(p.y, p.z, p.x);
  else if (lit<T>(1.5) * p.z < mh) q = V3<T>(p.z, p.x, p.y);
  // 1/sqrt(3), rounded down in float: never over 1-Lipschitz.
  else return saturate(mh * lit<T>(0.57735026918962573) * T(2));
  T k = clamp(lit<T>(0.5) * (q.z - q.y + s), T(0), s);
  return sdf_length(V3<T>(q.x, q.y - s + k, q.z - k));
}
struct OctahedronBody {
  static constexpr std::array<const char*, 1> fields{"size"};
  template <typename T> static constexpr auto fn = &octahedron<T>;
};

Bounds octahedron_bounds(const BoundsInput& in) {
  double s = size_of(in, 0);
  return Bounds::centred(s, s, s);
}

}  // namespace

SDFC_KIND(Octahedron, "octahedron", 9);
template <> NodeKind define_kind<KindId::Octahedron>() {
  NodeKind k{KindId::Octahedron, "octahedron", Category::Primitive,
               "a regular octahedron with vertices at distance size on each axis",
               "Quilez's exact octahedron on abs(p)", Exactness::Exact, "",
               {flt("size", kNonNegative, "centre-to-vertex distance")}};
  k.bounds = octahedron_bounds;
  k.bounds_doc = "[-size, size]^3";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<OctahedronBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_octahedron", {{"sdfc_octahedron", {"sdfc_length"}, R"(// The plane sum halved (exactly: powers of two), so that it does not overflow near the largest float.
float sdfc_octahedron(vec3 p, float s) {
  p = abs(p);
  float mh = p.x * 0.5 + p.y * 0.5 + p.z * 0.5 - s * 0.5;
  vec3 q;
  if (1.5 * p.x < mh) q = p;
  else if (1.5 * p.y < mh) q = p.yzx;
  else if (1.5 * p.z < mh) q = p.zxy;
  // 1/sqrt(3) rounded down (0.57735027 would be 1.4e-9 over 1-Lipschitz); past the largest float, it.
  else return clamp(mh * 0.577350259 * 2.0, -3.4028235e38, 3.4028235e38);
  float k = clamp(0.5 * (q.z - q.y + s), 0.0, s);
  return sdfc_length(vec3(q.x, q.y - s + k, q.z - k));
})"}});
  return k;
}

// ---- plane
namespace {

// dot(p, n) taken of p halved and doubled back (exact: powers of two), so that its partial sums do not
// overflow at coordinates near the largest float ((3e38, 3e38, -3e38) on the unit diagonal: inf,
// where the distance is 1.7e38); saturated where the distance itself is past it (issue 26).
template <typename T> T plane(V3<T> p, V3<T> n, T offset) { return saturate(dot(p * lit<T>(0.5), n) * T(2) - offset); }
struct PlaneBody {
  static constexpr std::array<const char*, 2> fields{"normal", "offset"};
  template <typename T> static constexpr auto fn = &plane<T>;
};

// As plane(): p halved and the dot product doubled (exact), so that no partial sum overflows.
Task<std::string> emit_plane(KindEmitter& w, std::string p) {
  co_return w.dist(glsl_saturated("dot(" + p + " * 0.5, " + w.arg("normal") + ") * 2.0 - " + w.arg("offset")));
}

// The value is a dot product with the point: its rounding grows with |p|.
void plane_tolerance(ToleranceSite& s, std::size_t) { s.sens = 6.0 * (1.0 + s.mq); }

// A half-space is bounded on one side of one axis when its normal is a constant axis direction
// (dot(p, +-e) - offset is then exactly the distance to the solid); any other plane is unbounded.
Bounds plane_bounds(const BoundsInput& in) {
  Bounds b;
  if (!in.arg_const[0]) return b;
  int axis = -1, zeros = 0;
  for (int a = 0; a < 3; ++a) {
    if (in.args[0][a].lo == 0) ++zeros;
    else axis = a;
  }
  if (zeros != 2) return b;
  double sign = in.args[0][axis].lo;  // +-1 after normalization
  if (sign > 0) b.hi[axis] = in.args[1][0].hi;   // solid where p.axis <= offset
  else b.lo[axis] = -in.args[1][0].hi;           // solid where -p.axis <= offset
  return b;
}

}  // namespace

SDFC_KIND(Plane, "plane", 7);
template <> NodeKind define_kind<KindId::Plane>() {
  NodeKind k{KindId::Plane, "plane", Category::Primitive, "a half-space; solid below the plane",
               "dot(p, normalize(normal)) - offset", Exactness::Exact, "",
               {{"normal", FieldType::Vec3, false, {0, 1, 0}, kAny, {}, {}, 0, "outward normal, any non-zero length", Lowered::Normalized},
                flt_opt("offset", 0.0, kAny, "signed distance of the plane from the origin along the normal")}};
  k.bounds = plane_bounds;
  k.bounds_doc = "one side of one axis for a constant axis normal; else unbounded";
  k.tolerance = plane_tolerance;
  k.cpu = cpu_body<PlaneBody>(Form::Leaf);
  k.glsl = glsl_emit(emit_plane);
  return k;
}

}  // namespace sdfc
