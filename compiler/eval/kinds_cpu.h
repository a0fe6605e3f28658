#pragma once
// CPU implementations of each node kind, one function per kind, spelled to match the GLSL helpers in
// glsl/kinds_glsl.cpp operation for operation (same order of float operations, GLSL built-in
// semantics), so float results agree to rounding of the built-ins (length, exp2, log2...).
#include <limits>

#include "eval/math.h"

namespace sdfc::cpu {

// Minimal GLSL-like vectors, generic over float, double and Dual (glm wants arithmetic types).
template <typename T> struct V2 {
  T x, y;
  V2() : x(0), y(0) {}
  V2(T a, T b) : x(a), y(b) {}
};
template <typename T> struct V3 {
  T x, y, z;
  V3() : x(0), y(0), z(0) {}
  explicit V3(T a) : x(a), y(a), z(a) {}
  V3(T a, T b, T c) : x(a), y(b), z(c) {}
  T& operator[](int i) { return i == 0 ? x : i == 1 ? y : z; }
  T operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};
template <typename T> V3<T> operator+(V3<T> a, V3<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <typename T> V3<T> operator-(V3<T> a, V3<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <typename T> V3<T> operator*(V3<T> a, V3<T> b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
template <typename T> V3<T> operator/(V3<T> a, V3<T> b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
template <typename T> V3<T> operator*(V3<T> a, T s) { return {a.x * s, a.y * s, a.z * s}; }
template <typename T> V3<T> operator/(V3<T> a, T s) { return {a.x / s, a.y / s, a.z / s}; }
template <typename T> V2<T> operator+(V2<T> a, V2<T> b) { return {a.x + b.x, a.y + b.y}; }
template <typename T> V2<T> operator-(V2<T> a, V2<T> b) { return {a.x - b.x, a.y - b.y}; }
template <typename T> V2<T> operator*(V2<T> a, T s) { return {a.x * s, a.y * s}; }

template <typename T> T mod(T x, T y) { return mod_(x, y); }
template <typename T> T clamp(T x, T lo, T hi) { return clamp_(x, lo, hi); }
template <typename T> T length(V3<T> v) { return sqrt_(v.x * v.x + v.y * v.y + v.z * v.z); }
template <typename T> T length(V2<T> v) { return sqrt_(v.x * v.x + v.y * v.y); }
template <typename T> T dot(V3<T> a, V3<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <typename T> T dot(V2<T> a, V2<T> b) { return a.x * b.x + a.y * b.y; }
template <typename T> V3<T> vmax(V3<T> v, T m) { return {max_(v.x, m), max_(v.y, m), max_(v.z, m)}; }
template <typename T> V2<T> vmax(V2<T> v, T m) { return {max_(v.x, m), max_(v.y, m)}; }
template <typename T> V3<T> vabs(V3<T> v) { return {abs_(v.x), abs_(v.y), abs_(v.z)}; }

// The largest finite value of T's precision: 3.4028235e38 for float (and the shader), 1.8e308 for
// double. Where a float result would overflow, it is this instead (issue 26; spec/nodes.md).
template <typename T> T largest() { return T(std::numeric_limits<typename ScalarOf<T>::type>::max()); }
// x, or the largest finite value of its sign where x overflowed: the same x wherever it is finite.
// A coloured distance keeps its colour and margins (the bound is not a surface).
template <typename T> T saturate(T x) { return clamp_(x, -largest<T>(), largest<T>()); }
template <typename S> Coloured<S> saturate(Coloured<S> x) { return with_value(x, saturate(x.v)); }
template <typename T> V3<T> vsaturate(V3<T> v) { return {saturate(v.x), saturate(v.y), saturate(v.z)}; }

// length() that does not overflow: the squares of components beyond about 1.8e19 overflow a float
// (three nested scale(1e-6) around a unit sphere gave +inf at |p| >= 18.5). At or past 2^62 the
// vector is scaled by 2^-66 first and the length by 2^66 after: powers of two, so the scaling itself
// is exact, and below 2^62 the result is length()'s, bit for bit. A length past the largest float
// (|(3e38, 3e38, 0)| = 4.2e38) is the largest float: the nearest float below the length, so a
// distance made of it still never overestimates (issue 26). The twin of the GLSL helper sdfc_length
// (glsl/kinds_glsl.cpp). cpu::length stays GLSL's built-in, for the full shader's twin.
template <typename T> T sdf_length(V3<T> v) {
  T l = length(v);
  return l < lit<T>(0x1p62) ? l : min_(length(v * lit<T>(0x1p-66)) * lit<T>(0x1p66), largest<T>());
}
template <typename T> T sdf_length(V2<T> v) {
  T l = length(v);
  return l < lit<T>(0x1p62) ? l : min_(length(v * lit<T>(0x1p-66)) * lit<T>(0x1p66), largest<T>());
}

constexpr double kMinBlend = 1.17549435e-38;  // below this a blend is hard (catalogue.h)

template <typename T> T sphere(V3<T> p, T r) { return sdf_length(p) - r; }

template <typename T> T box(V3<T> p, V3<T> b) {
  V3<T> q = vabs(p) - b;
  return sdf_length(vmax(q, T(0))) + min_(max_(q.x, max_(q.y, q.z)), T(0));
}

template <typename T> T round_box(V3<T> p, V3<T> b, T r) {
  V3<T> q = vabs(p) - b + V3<T>(r);
  return sdf_length(vmax(q, T(0))) + min_(max_(q.x, max_(q.y, q.z)), T(0)) - r;
}

template <typename T> T torus(V3<T> p, T major, T minor) {
  V2<T> q(sdf_length(V2<T>(p.x, p.z)) - major, p.y);
  return sdf_length(q) - minor;
}

template <typename T> T capsule(V3<T> p, V3<T> a, V3<T> b, T r) {
  V3<T> pa = p - a, ba = b - a;
  T dd = dot(ba, ba);
  T h = dd > T(0) ? clamp(dot(pa, ba) / dd, T(0), T(1)) : T(0);
  return sdf_length(pa - ba * h) - r;
}

template <typename T> T capped_cylinder(V3<T> p, T h, T r) {
  V2<T> d = V2<T>(sdf_length(V2<T>(p.x, p.z)), abs_(p.y)) - V2<T>(r, h);
  return min_(max_(d.x, d.y), T(0)) + sdf_length(vmax(d, T(0)));
}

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

// dot(p, n) taken of p halved and doubled back (exact: powers of two), so that its partial sums do not
// overflow at coordinates near the largest float ((3e38, 3e38, -3e38) on the unit diagonal: inf,
// where the distance is 1.7e38); saturated where the distance itself is past it (issue 26).
template <typename T> T plane(V3<T> p, V3<T> n, T offset) { return saturate(dot(p * lit<T>(0.5), n) * T(2) - offset); }

// (|p/r| - 1) * min(r): a bound with Lipschitz constant 1, exact for spheres. (Quilez's sharper
// k0*(k0-1)/k1 was measured at gradient norms of 1.08 for radii 1:2 and 28 for 1:10 outside the
// surface, and unbounded near the centre, so it could overshoot a sphere tracer.)
// Written as length(p * (m / r)) - m, m = min(r), so no intermediate exceeds |p|: p / r overflows
// float for a radius of 1e-30 (found by sdfc fuzz, seed 6).
template <typename T> T ellipsoid(V3<T> p, V3<T> r) {
  T m = min_(r.x, min_(r.y, r.z));
  return sdf_length(p * (V3<T>(m) / r)) - m;
}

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

// GLSL's sign(): -1, 0 or 1.
template <typename T> T sign_(T x) { return T(0) < x ? T(1) : x < T(0) ? T(-1) : T(0); }
// -1 below 0, else 1: the side of a boundary, where the distance beside it is 0 anyway (GLSL's
// sign(0) = 0 would zero a distance that is not 0 at a degenerate size).
template <typename T> T side_(T x) { return x < T(0) ? T(-1) : T(1); }
template <typename T> V3<T> cross(V3<T> a, V3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// The capped 2D distance of a prism or slab: d.x the section's signed distance, d.y the cap's.
template <typename T> T capped(V2<T> d) { return min_(max_(d.x, d.y), T(0)) + sdf_length(vmax(d, T(0))); }

template <typename T> T box_frame(V3<T> p, V3<T> b, T e) {
  V3<T> q = vabs(p) - b;
  V3<T> w = vabs(q + V3<T>(e)) - V3<T>(e);
  T dx = sdf_length(vmax(V3<T>(q.x, w.y, w.z), T(0))) + min_(max_(q.x, max_(w.y, w.z)), T(0));
  T dy = sdf_length(vmax(V3<T>(w.x, q.y, w.z), T(0))) + min_(max_(w.x, max_(q.y, w.z)), T(0));
  T dz = sdf_length(vmax(V3<T>(w.x, w.y, q.z), T(0))) + min_(max_(w.x, max_(w.y, q.z)), T(0));
  return min_(min_(dx, dy), dz);
}

// Regular prisms along y: abs(p).xz folded across the polygon's mirror lines (unit normals (nx, nz))
// into the wedge next to the +z side, whose half length is apothem * tan(pi / n).
template <typename T> T hex_prism(V3<T> p, T r, T h) {
  const T nx = lit<T>(-0.8660254037844386), nz = lit<T>(0.5), tan30 = lit<T>(0.5773502691896258);
  T x = abs_(p.x), z = abs_(p.z);
  T f = T(2) * min_(nx * x + nz * z, T(0));
  x = x - f * nx;
  z = z - f * nz;
  V2<T> e(x - clamp(x, -tan30 * r, tan30 * r), z - r);
  return capped(V2<T>(sdf_length(e) * side_(e.y), abs_(p.y) - h));
}

template <typename T> T octagon_prism(V3<T> p, T r, T h) {
  const T nx = lit<T>(-0.9238795325112867), nz = lit<T>(0.3826834323650898), tan22 = lit<T>(0.41421356237309503);
  // At most 2^126 (8.5e37), so that the two reflections stay finite: at x = 3e38 the first made
  // -inf and inf, and the second inf - inf (issue 26). Clamping projects the point onto a box that
  // holds the prism (of radius below 7.8e37), so the value at the clamped point is no larger.
  T x = min_(abs_(p.x), lit<T>(0x1p126)), z = min_(abs_(p.z), lit<T>(0x1p126));
  T f = T(2) * min_(nx * x + nz * z, T(0));
  x = x - f * nx;
  z = z - f * nz;
  f = T(2) * min_(-nx * x + nz * z, T(0));
  x = x + f * nx;
  z = z - f * nz;
  V2<T> e(x - clamp(x, -tan22 * r, tan22 * r), z - r);
  return capped(V2<T>(sdf_length(e) * side_(e.y), abs_(p.y) - h));
}

// 0.8660254 is below sqrt(3) / 2 in float and double: the side planes' normals are at most unit.
// Saturated: the side plane's sum overflows only where the distance is past the largest float.
template <typename T> T tri_prism(V3<T> p, T r, T h) {
  return saturate(max_(abs_(p.y) - h, max_(abs_(p.x) * lit<T>(0.8660254) + p.z * lit<T>(0.5), -p.z) - r * lit<T>(0.5)));
}

template <typename T> T link(V3<T> p, T le, T r1, T r2) {
  V2<T> q(p.x, max_(abs_(p.y) - le, T(0)));
  return sdf_length(V2<T>(sdf_length(q) - r1, p.z)) - r2;
}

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

// sc = (sin, cos) of the half arc. Past the arc's end (sin(angle of p.xz from +z - the half arc) > 0)
// the nearest centre point is the end, R sc; within it, the ring. No |p|^2 + R^2 - 2 R k: that
// difference cancels near the centre line.
template <typename T> T capped_torus(V3<T> p, T R, T r, V3<T> sc) {
  T x = abs_(p.x);
  if (sc.y * x > sc.x * p.z) return sdf_length(V3<T>(x - R * sc.x, p.y, p.z - R * sc.y)) - r;
  return sdf_length(V2<T>(sdf_length(V2<T>(x, p.z)) - R, p.y)) - r;
}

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

template <typename T> T cut_hollow_sphere(V3<T> p, T r, T h, T t) {
  T rho = sdf_length(V2<T>(p.x, p.z));
  T w = sqrt_(max_(r * r - h * h, T(0)));
  T d = h * rho < w * p.y ? sdf_length(V2<T>(rho - w, p.y - h)) : abs_(sdf_length(V2<T>(rho, p.y)) - r);
  return d - t;
}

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

template <typename T> T rounded_cylinder(V3<T> p, T h, T r, T rr) {
  return capped(V2<T>(sdf_length(V2<T>(p.x, p.z)) - r + rr, abs_(p.y) - h + rr)) - rr;
}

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

template <typename T> T infinite_cylinder(V3<T> p, T r) { return sdf_length(V2<T>(p.x, p.z)) - r; }

// The distance to a segment's points a + t (b - a); a == b: to a.
template <typename T> T segment_distance(V3<T> p, V3<T> a, V3<T> b) {
  V3<T> pa = p - a, ba = b - a;
  T dd = dot(ba, ba);
  return sdf_length(pa - ba * (dd > T(0) ? clamp(dot(pa, ba) / dd, T(0), T(1)) : T(0)));
}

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

// k * x, an angle in radians (or a sine's argument) that grows with a coordinate, with x first
// clamped to +-h / max(|k|, 1/2), h half the largest value (float: 1.7e38, about 2^127): rate 3600
// (k = 62.8 per unit) at y = 6e36 made 3.8e38, past the largest float, and sin(inf) is NaN (issue
// 26). The clamp binds only where |k x| would pass h (to the division's rounding; never for
// |k| <= 1/2, whose limit is the largest value, nor in double at a float's coordinates); elsewhere the angle is k * x, bit for bit. Where it binds, a
// float x cannot resolve the phase: one float step of x turns the angle by |k| ulp(x) >= h 2^-24,
// about 2^103 radians, so every angle is the exact field's at a point within float's own spacing
// of x (the tolerance walk allows the twist (1 + |q|) (2^-11 + 8 u (1 + a)) for its turn, far past
// any value there); the turned point, or the sine, is as good as float can make it, and finite.
// As sdfc_turn_angle spells it.
template <typename T> T turn_limit(T k) { return largest<T>() * lit<T>(0.5) / max_(abs_(k), lit<T>(0.5)); }
template <typename T> T turn_angle(T k, T x) {
  T limit = turn_limit(k);
  return k * clamp_(x, -limit, limit);
}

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

// displace's offset: a sin(f x) sin(f y) sin(f z), as sdfc_displacement spells it, with x, y and z
// clamped as turn_angle clamps them: frequency 1000 at x = 1e36 overflowed to sin(inf) = NaN (issue
// 26). Any phase gives a sine in [-1, 1], so the offset stays within |a|, the bound spec/nodes.md
// gives.
template <typename T> T displacement(V3<T> p, T a, T f) {
  T limit = turn_limit(f);
  V3<T> q(clamp_(p.x, -limit, limit), clamp_(p.y, -limit, limit), clamp_(p.z, -limit, limit));
  return a * (sin_(f * q.x) * sin_(f * q.y) * sin_(f * q.z));
}

// As the GLSL helpers: branch-free, k below kMinBlend divides by kMinBlend instead (h stays below 1
// and the correction below k, so the blend is the hard minimum up to less than kMinBlend).
template <typename T> T smin_quadratic(T a, T b, T k) {
  T h = max_(k - abs_(a - b), T(0)) / max_(k, lit<T>(kMinBlend));
  return min_(a, b) - h * h * k * lit<T>(0.25);
}

template <typename T> T smin_cubic(T a, T b, T k) {
  T h = max_(k - abs_(a - b), T(0)) / max_(k, lit<T>(kMinBlend));
  return min_(a, b) - h * h * h * k * lit<T>(0.16666666666666666);
}

// Shifted by the minimum so one exponent is exactly 0: no underflow to log2(0) for distant points.
template <typename T> T smin_exponential(T a, T b, T k) {
  if (k < lit<T>(kMinBlend)) return min_(a, b);
  T m = min_(a, b);
  return m - k * log2_(exp2_((m - a) / k) + exp2_((m - b) / k));
}

// On dual numbers the polynomial blends take their derivative from the smooth formula, not from the
// branches min() and abs() pick: where a == b, min(a, b) takes a's derivative while abs(a - b) takes
// the side where a > b (so min should have been b's), and the gradient came out as (3a' - b') / 2
// instead of (a' + b') / 2 (on the seam of two unit spheres, (2, 0, 0) where it is 0). With u =
// |a - b| and h = max(k - u, 0) / k, the value is min(a, b) - c(h) k, and its partials are
//   quadratic (c = h^2 / 4): d/d(larger) = h / 2,   d/d(smaller) = 1 - h / 2,   d/dk = -h (2 - h) / 4
//   cubic     (c = h^3 / 6): d/d(larger) = h^2 / 2, d/d(smaller) = 1 - h^2 / 2, d/dk = -h^2 (3 - 2h) / 6
// and on the seam both children weigh 1/2. The value is the scalar formula's, bit for bit.
// The weight of a in smin(a, b, k): d smin / d a, which is 1 - (d smin / d b) (spec/nodes.md,
// "Colour": the blends mix colours by it). As the GLSL helpers sdfc_smin_weight_*.
template <typename S> S smin_weight(int kernel, S a, S b, S k) {
  if (kernel == 2) {
    if (k < lit<S>(kMinBlend)) return b < a ? S(0) : S(1);
    S m = min_(a, b);
    S ea = exp2_((m - a) / k), eb = exp2_((m - b) / k);
    return ea / (ea + eb);
  }
  S h = max_(k - abs_(a - b), S(0)) / max_(k, lit<S>(kMinBlend));
  S w_larger = kernel == 1 ? h * h * lit<S>(0.5) : h * lit<S>(0.5);
  return a < b ? S(1) - w_larger : b < a ? w_larger : lit<S>(0.5);
}
// A bound on the rate of change of smin_weight with a - b, times k: 1/4 for the exponential (its
// largest is ln 2 / 4), 1/2 for the quadratic, 1 for the cubic (h <= 1).
inline double smin_weight_slope(int kernel) { return kernel == 2 ? 0.25 : kernel == 1 ? 1.0 : 0.5; }

template <typename S> Dual<S> smin_polynomial_dual(bool cubic, Dual<S> a, Dual<S> b, Dual<S> k) {
  S v = cubic ? smin_cubic(a.v, b.v, k.v) : smin_quadratic(a.v, b.v, k.v);
  S h = max_(k.v - abs_(a.v - b.v), S(0)) / max_(k.v, lit<S>(kMinBlend));
  S wa = smin_weight(cubic ? 1 : 0, a.v, b.v, k.v);
  S wb = S(1) - wa;
  S wk = cubic ? -(h * h * (S(3) - S(2) * h)) / S(6) : -(h * (S(2) - h)) / S(4);
  Dual<S> r(v);
  for (int i = 0; i < 3; ++i) r.d[i] = wa * a.d[i] + wb * b.d[i] + wk * k.d[i];
  return r;
}
template <typename S> Dual<S> smin_quadratic(Dual<S> a, Dual<S> b, Dual<S> k) { return smin_polynomial_dual(false, a, b, k); }
template <typename S> Dual<S> smin_cubic(Dual<S> a, Dual<S> b, Dual<S> k) { return smin_polynomial_dual(true, a, b, k); }

template <typename T> T smin(int kernel, T a, T b, T k) {
  switch (kernel) {
    case 1: return smin_cubic(a, b, k);
    case 2: return smin_exponential(a, b, k);
    default: return smin_quadratic(a, b, k);
  }
}

// A blend of two coloured distances: the distance is the plain blend's, the colour the sides' mixed
// by a's weight (as GLSL's mix(b, a, w)). Where the colours differ, the margin is what moves the
// weight by kBlendColourStep / (the largest component difference), and the slack grows by that step.
template <typename S> Coloured<S> smin(int kernel, Coloured<S> a, Coloured<S> b, Coloured<S> k) {
  const S value = smin(kernel, a.v, b.v, k.v);
  if (k.v < lit<S>(kMinBlend)) return with_value(min_(a, b), value);  // the hard operation: min's decision
  Coloured<S> r = b < a ? b : a;
  r.v = value;
  r.painted = a.painted || b.painted;
  r.margin = std::min(a.margin, b.margin);
  r.slack = std::max(a.slack, b.slack);
  if (a.same_colour(b)) return r;
  const S w = smin_weight(kernel, a.v, b.v, k.v);
  S spread = 0;
  for (int i = 0; i < 3; ++i) {
    r.c[i] = b.c[i] * (S(1) - w) + a.c[i] * w;
    spread = std::max(spread, S(std::fabs(a.c[i] - b.c[i])));
  }
  r.margin = std::min(r.margin, S(kBlendColourStep * k.v / (smin_weight_slope(kernel) * spread)));
  r.slack += S(kBlendColourStep);
  return r;
}

// A color node's colour on a coloured distance: painted over whatever the child had, which no
// longer matters (no margin, no slack). A plain distance has no colour to paint.
template <typename T, typename S> void paint(T& d, const S* rgb) {
  if constexpr (is_coloured<T>) {
    for (int i = 0; i < 3; ++i) d.c[i] = static_cast<decltype(d.v)>(rgb[i]);
    d.painted = true;
    d.margin = std::numeric_limits<decltype(d.v)>::infinity();
    d.slack = 0;
  }
}

template <typename T> T repeat_axis(T x, T c) {
  if (!(c > T(0))) return x;
  return mod(x + lit<T>(0.5) * c, c) - lit<T>(0.5) * c;
}

template <typename T> T repeat_finite_axis(T x, T s, T n) {
  if (!(s > T(0))) return x;
  T shifted = x + s * ((n - T(1)) * lit<T>(0.5));
  T index = clamp(floor_(shifted / s + lit<T>(0.5)), T(0), n - T(1));
  return shifted - s * index;
}

// The culling test of a union's groups (passes/culling.h), as the GLSL helper sdfc_box_distance and
// the test around it spell it: visit where growth * distance(p, [lo, hi]) <= max(best + reach, 0).
template <typename T> T box_distance(V3<T> p, V3<T> lo, V3<T> hi) {
  V3<T> o(max_(lo.x - p.x, p.x - hi.x), max_(lo.y - p.y, p.y - hi.y), max_(lo.z - p.z, p.z - hi.z));
  return sdf_length(vmax(o, T(0)));
}
template <typename T> bool cull_visits(V3<T> p, V3<T> lo, V3<T> hi, T growth, T best, T reach) {
  return growth * box_distance(p, lo, hi) <= max_(best + reach, T(0));
}

}  // namespace sdfc::cpu
