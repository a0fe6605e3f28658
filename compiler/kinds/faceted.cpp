// Pyramids, rhombi and triangles (exact distances are Quilez's, "Distance functions",
// iquilezles.org, in sdfc's spelling: lengths through sdf_length, finite at zero sizes).
#include <algorithm>
#include <array>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using cpu::V2;
using cpu::V3;
using namespace cpu;

// ---- pyramid
namespace {

// Quilez's pyramid on the unit base [-1/2, 1/2]^2 at y = 0 and height hu, at q = (p + (0, H/2, 0)) / s
// with s = 2 half_base, times s. The squared distances of his formula are taken as lengths of
// vectors (sdf_length), so that far points do not overflow. His formula measures to the four side
// faces only; the base is added here: below its plane the nearest point is on the base square (the
// solid lies above it, within the square's prism), and inside, the base may be nearer than a face.
template <typename T> T pyramid(V3<T> p, T b, T H) {
  T s = T(2) * b;
  T hu = H / s;
  // The unit-base coordinates saturate at the largest float (a base of 2e-6 made 5e38 of 1e33, and
  // then inf - inf), which projects the point onto a box that holds the pyramid: the value there is
  // no larger; so does the result (issue 26). As sdfc_pyramid spells it.
  T px = saturate(abs_(p.x) / s), pz = saturate(abs_(p.z) / s), py = saturate((p.y + lit<T>(0.5) * H) / s);
  if (py < T(0)) return saturate(sdf_length(V3<T>(max_(px - lit<T>(0.5), T(0)), py, max_(pz - lit<T>(0.5), T(0)))) * s);
  if (pz > px) {
    T t = px;
    px = pz;
    pz = t;
  }
  px = px - lit<T>(0.5);
  pz = pz - lit<T>(0.5);
  T m2 = hu * hu + lit<T>(0.25);
  T m = sqrt_(m2);
  T qx = pz, qy = hu * py - lit<T>(0.5) * px, qz = hu * px + lit<T>(0.5) * py;
  T c = max_(-qx, T(0));
  T t = clamp((qy - lit<T>(0.5) * pz) / (m2 + lit<T>(0.25)), T(0), T(1));
  T da = sdf_length(V3<T>(m * (qx + c), qy, qz));
  T db = sdf_length(V3<T>(m * (qx + lit<T>(0.5) * t), qy - m2 * t, qz));
  T d = min_(qy, -qx * m2 - qy * lit<T>(0.5)) > T(0) ? abs_(qz) : min_(da, db);
  // At or above the base plane: inside where below every face (qz < 0), the nearer of face and base.
  return saturate((qz < T(0) ? max_(-(d / m), -py) : d / m) * s);
}
struct PyramidBody {
  static constexpr std::array<const char*, 2> fields{"half_base", "height"};
  template <typename T> static constexpr auto fn = &pyramid<T>;
};

// Base [-half_base, half_base]^2 at y = -height / 2, apex at y = +height / 2.
Bounds pyramid_bounds(const BoundsInput& in) {
  double b = size_of(in, 0), h = 0.5 * size_of(in, 1);
  return Bounds::centred(b, h, b);
}

}  // namespace

SDFC_KIND(Pyramid, "pyramid", 35);
template <> NodeKind define_kind<KindId::Pyramid>() {
  NodeKind k{KindId::Pyramid, "pyramid", Category::Primitive,
               "a square pyramid: base at y = -height / 2, apex at y = +height / 2",
               "Quilez's pyramid on a unit base (its four faces), scaled by 2 half_base, and the base", Exactness::Exact, "",
               {flt("half_base", kSizeRatio, "half the base's edge length"),
                flt("height", Range{0.0, 1e6}, "base to apex")}};
  k.bounds = pyramid_bounds;
  k.bounds_doc = "xz: half_base; y: height / 2";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<PyramidBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_pyramid", {{"sdfc_pyramid", {"sdfc_length"}, R"(// Quilez's pyramid on a unit base at (p + (0, H/2, 0)) / s, s = 2 b, times s; its squared
// distances taken as lengths, so far points do not overflow; plus the base (below it, and inside).
float sdfc_pyramid(vec3 p, float b, float H) {
  float s = 2.0 * b;
  float hu = H / s;
  float px = clamp(abs(p.x) / s, -3.4028235e38, 3.4028235e38);  // the unit-base point saturated
  float pz = clamp(abs(p.z) / s, -3.4028235e38, 3.4028235e38);
  float py = clamp((p.y + 0.5 * H) / s, -3.4028235e38, 3.4028235e38);
  if (py < 0.0) return clamp(sdfc_length(vec3(max(px - 0.5, 0.0), py, max(pz - 0.5, 0.0))) * s, -3.4028235e38, 3.4028235e38);
  if (pz > px) {
    float t = px;
    px = pz;
    pz = t;
  }
  px = px - 0.5;
  pz = pz - 0.5;
  float m2 = hu * hu + 0.25;
  float m = sqrt(m2);
  float qx = pz;
  float qy = hu * py - 0.5 * px;
  float qz = hu * px + 0.5 * py;
  float c = max(-qx, 0.0);
  float t = clamp((qy - 0.5 * pz) / (m2 + 0.25), 0.0, 1.0);
  float da = sdfc_length(vec3(m * (qx + c), qy, qz));
  float db = sdfc_length(vec3(m * (qx + 0.5 * t), qy - m2 * t, qz));
  float d = min(qy, -qx * m2 - qy * 0.5) > 0.0 ? abs(qz) : min(da, db);
  return clamp((qz < 0.0 ? max(-(d / m), -py) : d / m) * s, -3.4028235e38, 3.4028235e38);
})"}});
  return k;
}

// ---- rhombus
namespace {

// x and z at most 2^100 (1.3e30), so that la (la - 2 x) and the side's products stay finite for
// half diagonals below 2^24 (x = 3e38 made 2 x inf, and 0 * inf or inf - inf NaN; issue 26): the
// point projected onto a box that holds the rhombus, where the value is no larger. Below 2^100 the
// value is as before, bit for bit. As sdfc_rhombus spells it.
template <typename T> T rhombus(V3<T> p, T la, T lb, T h, T ra) {
  T x = min_(abs_(p.x), lit<T>(0x1p100)), z = min_(abs_(p.z), lit<T>(0x1p100));
  T bb = la * la + lb * lb;
  T f = bb > T(0) ? clamp((la * (la - T(2) * x) - lb * (lb - T(2) * z)) / bb, T(-1), T(1)) : T(0);
  V2<T> e(x - lit<T>(0.5) * la * (T(1) - f), z - lit<T>(0.5) * lb * (T(1) + f));
  return capped(V2<T>(sdf_length(e) * side_(x * lb + z * la - la * lb) - ra, abs_(p.y) - h));
}
struct RhombusBody {
  static constexpr std::array<const char*, 4> fields{"half_width", "half_depth", "half_height", "radius"};
  template <typename T> static constexpr auto fn = &rhombus<T>;
};

// Half diagonals along x and z, half height along y, grown by the edge radius in x and z.
Bounds rhombus_bounds(const BoundsInput& in) {
  double r = size_of(in, 3);
  return Bounds::centred(size_of(in, 0) + r, size_of(in, 2), size_of(in, 1) + r);
}

}  // namespace

SDFC_KIND(Rhombus, "rhombus", 36);
template <> NodeKind define_kind<KindId::Rhombus>() {
  NodeKind k{KindId::Rhombus, "rhombus", Category::Primitive,
               "a rhombus slab: diagonals along x and z, extruded along y, its edges rounded",
               "the 2D rhombus distance minus radius, capped at abs(p.y) = half_height", Exactness::Exact, "",
               {flt("half_width", kNonNegative, "half the diagonal along x"),
                flt("half_depth", kNonNegative, "half the diagonal along z"),
                flt("half_height", kNonNegative, "half the thickness along y"),
                flt("radius", kNonNegative, "rounding of the rhombus's corners, added outside it")}};
  k.bounds = rhombus_bounds;
  k.bounds_doc = "x: half_width + radius; y: half_height; z: half_depth + radius";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<RhombusBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_rhombus", {{"sdfc_rhombus", {"sdfc_capped"}, R"(// x and z at most 2^100, so that the products below stay finite.
float sdfc_rhombus(vec3 p, float la, float lb, float h, float ra) {
  float x = min(abs(p.x), 1.2676506e30);
  float z = min(abs(p.z), 1.2676506e30);
  float bb = la * la + lb * lb;
  float f = bb > 0.0 ? clamp((la * (la - 2.0 * x) - lb * (lb - 2.0 * z)) / bb, -1.0, 1.0) : 0.0;
  vec2 e = vec2(x - 0.5 * la * (1.0 - f), z - 0.5 * lb * (1.0 + f));
  float side = x * lb + z * la - la * lb < 0.0 ? -1.0 : 1.0;
  return sdfc_capped(vec2(sdfc_length(e) * side - ra, abs(p.y) - h));
})"}});
  return k;
}

// ---- triangle
namespace {


// Over the inside (the three edge tests agree, as Quilez's sign sum >= 2 says), the distance to the
// plane; elsewhere, and for corners on one line (no normal), the nearest edge. The normal is
// normalized first so that nothing squares a far point's coordinates, and taken at the corner
// opposite the longest edge: cross(ba, ac) = cross(cb, ba) = cross(ac, cb), but of two long, nearly
// parallel edges the product cancels (a corner at 1e6 and two near the origin: a normal 10% off in
// float, and the inside test failing 34,000 units from any edge; found by the eval fuzzer).
// The point is first clamped to +-2^100 (1.3e30) per axis, so that no dot product of an edge and
// p - a corner overflows for corners within 2^24 (corners at 1000 and p = 1e36: dot(pa, ba) past the
// largest float, inf - inf, NaN; issue 26): projected onto a box that holds the triangle, where the
// value is no larger. Below 2^100 the value is as before, bit for bit. As sdfc_triangle spells it.
template <typename T> T triangle(V3<T> p, V3<T> a, V3<T> b, V3<T> c, T t) {
  const T big_p = lit<T>(0x1p100);
  p = V3<T>(clamp_(p.x, -big_p, big_p), clamp_(p.y, -big_p, big_p), clamp_(p.z, -big_p, big_p));
  V3<T> ba = b - a, cb = c - b, ac = a - c;
  T lab = dot(ba, ba), lbc = dot(cb, cb), lca = dot(ac, ac);
  V3<T> nor = lbc >= lab && lbc >= lca ? cross(ba, ac) : lab >= lca ? cross(ac, cb) : cross(cb, ba);
  T big = max_(abs_(nor.x), max_(abs_(nor.y), abs_(nor.z)));
  if (big > T(0)) {
    V3<T> n = nor / big;
    n = n / length(n);
    // Each edge's side from its corner nearer p: from the far one the dot product of two long
    // vectors cancels (a needle's tip near p, its other corners 1730 away: 0.04 where the test is
    // -0.058, so the tip's outside counted as inside; found by the eval fuzzer).
    V3<T> pa = p - a, pb = p - b, pc = p - c;
    T da = dot(pa, pa), db = dot(pb, pb), dc = dot(pc, pc);
    T s = sign_(dot(cross(ba, n), da <= db ? pa : pb)) + sign_(dot(cross(cb, n), db <= dc ? pb : pc)) +
          sign_(dot(cross(ac, n), dc <= da ? pc : pa));
    if (s >= T(2)) return abs_(dot(n, p - a)) - t;
  }
  return min_(min_(segment_distance(p, a, b), segment_distance(p, b, c)), segment_distance(p, c, a)) - t;
}
// Over the inside the value is dot(n, p - a), n from the edges' cross product: rounding an edge by e
// tilts n by about e / h (h the triangle's smallest altitude), which moves the value by that times
// |p - a|. A sliver is ill-conditioned in its corners (the eval fuzzer: corners 1000 out, an altitude
// of 0.42, 0.005 off at the origin against a budget of 0.001).
void triangle_tolerance(ToleranceSite& s, std::size_t) {
  using V3d = V3<double>;
  const V3d a = s.args->v3("a"), ba = s.args->v3("b") - a, ca = s.args->v3("c") - a;
  const V3d cb = s.args->v3("c") - s.args->v3("b");
  const double area2 = length(cross(ba, ca));
  const double longest = std::max({length(ba), length(ca), length(cb)});
  if (area2 > 0.0) {
    const double tilt = length(s.q - a) * longest / area2;  // |p - a| / h
    s.m = 1.0 + s.mq + s.c * (1.0 + tilt);
    s.sens = 2.0 * (1.0 + tilt);
  }
}

struct TriangleBody {
  static constexpr std::array<const char*, 4> fields{"a", "b", "c", "thickness"};
  template <typename T> static constexpr auto fn = &triangle<T>;
};

// The hull of its corners, grown by the thickness.
Bounds triangle_bounds(const BoundsInput& in) {
  Bounds b;
  double t = size_of(in, 3);
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::min({in.args[0][a].lo, in.args[1][a].lo, in.args[2][a].lo}) - t;
    b.hi[a] = std::max({in.args[0][a].hi, in.args[1][a].hi, in.args[2][a].hi}) + t;
  }
  return b;
}

}  // namespace

SDFC_KIND(Triangle, "triangle", 40);
template <> NodeKind define_kind<KindId::Triangle>() {
  NodeKind k{KindId::Triangle, "triangle", Category::Primitive, "a triangle with corners a, b and c, thickened",
               "the distance to the triangle (its plane over the inside, its nearest edge elsewhere) - thickness",
               Exactness::Exact, "thickness 0: exact and unsigned (never negative)",
               {vec_opt("a", {-0.5, -0.5, 0}, kCorner, "first corner"), vec_opt("b", {0.5, -0.5, 0}, kCorner, "second corner"),
                vec_opt("c", {0, 0.5, 0}, kCorner, "third corner"),
                flt_opt("thickness", 0.0, kNonNegative, "half the slab's thickness (its edges are rounded)")}};
  k.bounds = triangle_bounds;
  k.bounds_doc = "the corners' hull grown by the thickness";
  k.tolerance = triangle_tolerance;
  k.cpu = cpu_body<TriangleBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_triangle", {{"sdfc_triangle", {"sdfc_segment_distance"}, R"(// Over the inside the plane's distance, elsewhere (and for corners on one line) the nearest edge's.
// The normal from the corner opposite the longest edge: two long, nearly parallel edges cancel.
// Each edge's side is measured from its corner nearer p, for the same reason.
// p clamped to +-2^100 first, so that no dot product of an edge and p - a corner overflows.
float sdfc_triangle(vec3 p, vec3 a, vec3 b, vec3 c, float t) {
  p = clamp(p, -1.2676506e30, 1.2676506e30);
  vec3 ba = b - a;
  vec3 cb = c - b;
  vec3 ac = a - c;
  float lab = dot(ba, ba);
  float lbc = dot(cb, cb);
  float lca = dot(ac, ac);
  vec3 nor = lbc >= lab && lbc >= lca ? cross(ba, ac) : lab >= lca ? cross(ac, cb) : cross(cb, ba);
  float big = max(abs(nor.x), max(abs(nor.y), abs(nor.z)));
  if (big > 0.0) {
    vec3 n = nor / big;
    n = n / length(n);
    vec3 pa = p - a;
    vec3 pb = p - b;
    vec3 pc = p - c;
    float da = dot(pa, pa);
    float db = dot(pb, pb);
    float dc = dot(pc, pc);
    // Each edge's side from its corner nearer p (from the far one two long vectors cancel).
    float s = sign(dot(cross(ba, n), da <= db ? pa : pb)) + sign(dot(cross(cb, n), db <= dc ? pb : pc)) +
              sign(dot(cross(ac, n), dc <= da ? pc : pa));
    if (s >= 2.0) return abs(dot(n, p - a)) - t;
  }
  return min(min(sdfc_segment_distance(p, a, b), sdfc_segment_distance(p, b, c)), sdfc_segment_distance(p, c, a)) - t;
})"}});
  return k;
}

}  // namespace sdfc
