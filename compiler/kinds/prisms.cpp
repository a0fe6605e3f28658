// Box frames and regular prisms along the y axis (exact distances are Quilez's, "Distance
// functions", iquilezles.org, in sdfc's spelling: lengths through sdf_length, finite at zero sizes).
#include <array>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using cpu::V2;
using cpu::V3;
using namespace cpu;

// ---- box_frame
namespace {

template <typename T> T box_frame(V3<T> p, V3<T> b, T e) {
  V3<T> q = vabs(p) - b;
  V3<T> w = vabs(q + V3<T>(e)) - V3<T>(e);
  T dx = sdf_length(vmax(V3<T>(q.x, w.y, w.z), T(0))) + min_(max_(q.x, max_(w.y, w.z)), T(0));
  T dy = sdf_length(vmax(V3<T>(w.x, q.y, w.z), T(0))) + min_(max_(w.x, max_(q.y, w.z)), T(0));
  T dz = sdf_length(vmax(V3<T>(w.x, w.y, q.z), T(0))) + min_(max_(w.x, max_(w.y, q.z)), T(0));
  return min_(min_(dx, dy), dz);
}
struct BoxFrameBody {
  static constexpr std::array<const char*, 2> fields{"half_size", "thickness"};
  template <typename T> static constexpr auto fn = &box_frame<T>;
};

}  // namespace

SDFC_KIND(BoxFrame, "box_frame", 26);
template <> NodeKind define_kind<KindId::BoxFrame>() {
  NodeKind k{KindId::BoxFrame, "box_frame", Category::Primitive, "the edges of a box, as square bars",
               "q = abs(p) - half_size; w = abs(q + thickness) - thickness; the nearest of the three bar families",
               Exactness::Exact, "",
               {vec("half_size", kNonNegative, "half the edge lengths, bars included"),
                flt("thickness", kNonNegative, "the bars' width, inward from the faces; at most the smallest half size")}};
  k.limits = {{"thickness", {"half_size"}}};
  k.bounds = bounds_rules::box;
  k.bounds_doc = "[-half_size, half_size]";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<BoxFrameBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_box_frame", {{"sdfc_box_frame", {"sdfc_length"}, R"(float sdfc_box_frame(vec3 p, vec3 b, float e) {
  vec3 q = abs(p) - b;
  vec3 w = abs(q + vec3(e)) - vec3(e);
  float dx = sdfc_length(max(vec3(q.x, w.y, w.z), 0.0)) + min(max(q.x, max(w.y, w.z)), 0.0);
  float dy = sdfc_length(max(vec3(w.x, q.y, w.z), 0.0)) + min(max(w.x, max(q.y, w.z)), 0.0);
  float dz = sdfc_length(max(vec3(w.x, w.y, q.z), 0.0)) + min(max(w.x, max(w.y, q.z)), 0.0);
  return min(min(dx, dy), dz);
})"}});
  return k;
}

// ---- the regular prisms' fold and section, which hex_prism and octagon_prism share
namespace {

// (x, z) reflected across the line through 0 of unit normal (nx, nz) where it lies on the line's
// negative side: one mirror of the polygon (as sdfc_fold_across spells it).
template <typename T> void fold_across(T& x, T& z, T nx, T nz) {
  T f = T(2) * min_(nx * x + nz * z, T(0));
  x = x - f * nx;
  z = z - f * nz;
}
// A regular prism's distance from its section point (x, z), folded into the wedge by the +z side
// (the side at z = r, half as long as t r), and its caps at |y| = h (as sdfc_regular_prism spells it).
template <typename T> T regular_prism(T x, T z, T t, T r, T y, T h) {
  V2<T> e(x - clamp(x, -t * r, t * r), z - r);
  return capped(V2<T>(sdf_length(e) * side_(e.y), abs_(y) - h));
}

const HelperSource kFoldAcross{"sdfc_fold_across", {}, R"(// q reflected across the line of unit normal n where it lies on its negative side.
vec2 sdfc_fold_across(vec2 q, vec2 n) {
  float f = 2.0 * min(n.x * q.x + n.y * q.y, 0.0);
  return vec2(q.x - f * n.x, q.y - f * n.y);
})"};
const HelperSource kRegularPrism{"sdfc_regular_prism", {"sdfc_capped"}, R"(// The section point q in the wedge by the +z side (half length t r), capped at |y| = h.
float sdfc_regular_prism(vec2 q, float t, float r, float y, float h) {
  vec2 e = vec2(q.x - clamp(q.x, -t * r, t * r), q.y - r);
  return sdfc_capped(vec2(sdfc_length(e) * (e.y < 0.0 ? -1.0 : 1.0), abs(y) - h));
})"};

}  // namespace

// ---- hex_prism
namespace {

// Regular prisms along y: abs(p).xz folded across the polygon's mirror lines (unit normals (nx, nz))
// into the wedge next to the +z side, whose half length is apothem * tan(pi / n).
template <typename T> T hex_prism(V3<T> p, T r, T h) {
  const T nx = lit<T>(-0.8660254037844386), nz = lit<T>(0.5), tan30 = lit<T>(0.5773502691896258);
  T x = abs_(p.x), z = abs_(p.z);
  fold_across(x, z, nx, nz);
  return regular_prism(x, z, tan30, r, p.y, h);
}
struct HexPrismBody {
  static constexpr std::array<const char*, 2> fields{"radius", "half_height"};
  template <typename T> static constexpr auto fn = &hex_prism<T>;
};

// Prisms along y: the regular polygon's circumradius (apothem / cos(pi / n), rounded up) in x and z.
Bounds hex_prism_bounds(const BoundsInput& in) {
  double r = 1.1547006 * size_of(in, 0), h = size_of(in, 1);
  return Bounds::centred(r, h, r);
}

}  // namespace

SDFC_KIND(HexPrism, "hex_prism", 27);
template <> NodeKind define_kind<KindId::HexPrism>() {
  NodeKind k{KindId::HexPrism, "hex_prism", Category::Primitive, "a hexagonal prism along the y axis",
               "abs(p).xz folded across the hexagon's 60-degree mirror, then a capped 2D distance", Exactness::Exact, "",
               {flt("radius", kNonNegative, "distance from the axis to each flat side (the apothem)"),
                flt("half_height", kNonNegative, "half the length along y")}};
  k.bounds = hex_prism_bounds;
  k.bounds_doc = "xz: radius / cos(30 degrees); y: half_height";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<HexPrismBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_hex_prism", {kFoldAcross, kRegularPrism, {"sdfc_hex_prism", {"sdfc_fold_across", "sdfc_regular_prism"}, R"(// abs(p).xz folded across the hexagon's mirror into the wedge by the +z side.
float sdfc_hex_prism(vec3 p, float r, float h) {
  vec2 q = sdfc_fold_across(abs(p.xz), vec2(-0.8660254, 0.5));
  return sdfc_regular_prism(q, 0.57735026, r, p.y, h);
})"}});
  return k;
}

// ---- octagon_prism
namespace {

template <typename T> T octagon_prism(V3<T> p, T r, T h) {
  const T nx = lit<T>(-0.9238795325112867), nz = lit<T>(0.3826834323650898), tan22 = lit<T>(0.41421356237309503);
  // At most 2^126 (8.5e37), so that the two reflections stay finite: at x = 3e38 the first made
  // -inf and inf, and the second inf - inf (issue 26). Clamping projects the point onto a box that
  // holds the prism (of radius below 7.8e37), so the value at the clamped point is no larger.
  T x = min_(abs_(p.x), lit<T>(0x1p126)), z = min_(abs_(p.z), lit<T>(0x1p126));
  fold_across(x, z, nx, nz);
  fold_across(x, z, -nx, nz);  // x - f (-nx) is x + f nx, bit for bit
  return regular_prism(x, z, tan22, r, p.y, h);
}
struct OctagonPrismBody {
  static constexpr std::array<const char*, 2> fields{"radius", "half_height"};
  template <typename T> static constexpr auto fn = &octagon_prism<T>;
};

Bounds octagon_prism_bounds(const BoundsInput& in) {
  double r = 1.0823923 * size_of(in, 0), h = size_of(in, 1);
  return Bounds::centred(r, h, r);
}

}  // namespace

SDFC_KIND(OctagonPrism, "octagon_prism", 28);
template <> NodeKind define_kind<KindId::OctagonPrism>() {
  NodeKind k{KindId::OctagonPrism, "octagon_prism", Category::Primitive, "an octagonal prism along the y axis",
               "abs(p).xz folded across the octagon's two mirrors, then a capped 2D distance", Exactness::Exact, "",
               {flt("radius", kNonNegative, "distance from the axis to each flat side (the apothem)"),
                flt("half_height", kNonNegative, "half the length along y")}};
  k.bounds = octagon_prism_bounds;
  k.bounds_doc = "xz: radius / cos(22.5 degrees); y: half_height";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<OctagonPrismBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_octagon_prism", {{"sdfc_octagon_prism", {"sdfc_fold_across", "sdfc_regular_prism"}, R"(// x and z at most 2^126, so that the two reflections stay finite.
float sdfc_octagon_prism(vec3 p, float r, float h) {
  vec2 q = min(abs(p.xz), 8.507059e37);
  q = sdfc_fold_across(q, vec2(-0.9238795, 0.38268343));
  q = sdfc_fold_across(q, vec2(0.9238795, 0.38268343));
  return sdfc_regular_prism(q, 0.41421357, r, p.y, h);
})"}});
  return k;
}

// ---- tri_prism
namespace {

// 0.8660254 is below sqrt(3) / 2 in float and double: the side planes' normals are at most unit.
// Saturated: the side plane's sum overflows only where the distance is past the largest float.
template <typename T> T tri_prism(V3<T> p, T r, T h) {
  return saturate(max_(abs_(p.y) - h, max_(abs_(p.x) * lit<T>(0.8660254) + p.z * lit<T>(0.5), -p.z) - r * lit<T>(0.5)));
}
struct TriPrismBody {
  static constexpr std::array<const char*, 2> fields{"radius", "half_height"};
  template <typename T> static constexpr auto fn = &tri_prism<T>;
};

// The triangular prism's value is the largest of its five planes' distances (a bound). Outside the
// prism it is at least 0.44 times the distance to it: the worst direction leaves a corner where two
// sides (normals 120 degrees apart) meet a cap, u = cos(a) m + sin(a) y with m the sides' unit
// mean, where the largest plane value max(cos(a) / 2, sin(a)) is least, 1 / sqrt(5) = 0.447.
Bounds tri_prism_bounds(const BoundsInput& in) {
  double r = size_of(in, 0), h = size_of(in, 1);
  Bounds b = Bounds::centred(r, h, r);
  b.growth = 0.44;
  return b;
}

}  // namespace

SDFC_KIND(TriPrism, "tri_prism", 29);
template <> NodeKind define_kind<KindId::TriPrism>() {
  NodeKind k{KindId::TriPrism, "tri_prism", Category::Primitive,
               "a prism along the y axis on an equilateral triangle with a vertex towards +z",
               "max(abs(p.y) - half_height, max(abs(p.x) * 0.8660254 + p.z / 2, -p.z) - radius / 2)", Exactness::Bound,
               "a bound (the largest of its planes' distances): exact inside and facing a side, less near its edges",
               {flt("radius", kNonNegative, "distance from the axis to each vertex (the circumradius)"),
                flt("half_height", kNonNegative, "half the length along y")}};
  k.bounds = tri_prism_bounds;
  k.bounds_doc = "xz: radius; y: half_height; growth 0.44 (the bound's slowest rise, at a corner)";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<TriPrismBody>(Form::Leaf);
  k.glsl = glsl_call("sdfc_tri_prism", {{"sdfc_tri_prism", {}, R"(float sdfc_tri_prism(vec3 p, float r, float h) {
  float d = max(abs(p.y) - h, max(abs(p.x) * 0.8660254 + p.z * 0.5, -p.z) - r * 0.5);
  return clamp(d, -3.4028235e38, 3.4028235e38);  // the side's sum is inf only past the largest float
})"}});
  return k;
}

}  // namespace sdfc
