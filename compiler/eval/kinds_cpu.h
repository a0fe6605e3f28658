#pragma once
// CPU implementations of each node kind, one function per kind, spelled to match the GLSL helpers in
// glsl/kinds_glsl.cpp operation for operation (same order of float operations, GLSL built-in
// semantics), so float results agree to rounding of the built-ins (length, exp2, log2...).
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

constexpr double kMinBlend = 1.17549435e-38;  // below this a blend is hard (catalogue.h)

template <typename T> T sphere(V3<T> p, T r) { return length(p) - r; }

template <typename T> T box(V3<T> p, V3<T> b) {
  V3<T> q = vabs(p) - b;
  return length(vmax(q, T(0))) + min_(max_(q.x, max_(q.y, q.z)), T(0));
}

template <typename T> T round_box(V3<T> p, V3<T> b, T r) {
  V3<T> q = vabs(p) - b + V3<T>(r);
  return length(vmax(q, T(0))) + min_(max_(q.x, max_(q.y, q.z)), T(0)) - r;
}

template <typename T> T torus(V3<T> p, T major, T minor) {
  V2<T> q(length(V2<T>(p.x, p.z)) - major, p.y);
  return length(q) - minor;
}

template <typename T> T capsule(V3<T> p, V3<T> a, V3<T> b, T r) {
  V3<T> pa = p - a, ba = b - a;
  T dd = dot(ba, ba);
  T h = dd > T(0) ? clamp(dot(pa, ba) / dd, T(0), T(1)) : T(0);
  return length(pa - ba * h) - r;
}

template <typename T> T capped_cylinder(V3<T> p, T h, T r) {
  V2<T> d = V2<T>(length(V2<T>(p.x, p.z)), abs_(p.y)) - V2<T>(r, h);
  return min_(max_(d.x, d.y), T(0)) + length(vmax(d, T(0)));
}

template <typename T> T capped_cone(V3<T> p, T h, T r1, T r2) {
  V2<T> q(length(V2<T>(p.x, p.z)), p.y);
  V2<T> k1(r2, h);
  V2<T> k2(r2 - r1, T(2) * h);
  V2<T> ca(q.x - min_(q.x, q.y < T(0) ? r1 : r2), abs_(q.y) - h);
  // dot(k2, k2) underflows to 0 in float for a tiny cone (half_height 1.2e-38, equal radii): then
  // the cone is a point and the segment parameter is 0 (found by sdfc fuzz, seed 53).
  T kk = dot(k2, k2);
  V2<T> cb = q - k1 + k2 * (kk > T(0) ? clamp(dot(k1 - q, k2) / kk, T(0), T(1)) : T(0));
  T s = (cb.x < T(0) && ca.y < T(0)) ? T(-1) : T(1);
  return s * sqrt_(min_(dot(ca, ca), dot(cb, cb)));
}

template <typename T> T plane(V3<T> p, V3<T> n, T offset) { return dot(p, n) - offset; }

// (|p/r| - 1) * min(r): a bound with Lipschitz constant 1, exact for spheres. (Quilez's sharper
// k0*(k0-1)/k1 was measured at gradient norms of 1.08 for radii 1:2 and 28 for 1:10 outside the
// surface, and unbounded near the centre, so it could overshoot a sphere tracer.)
// Written as length(p * (m / r)) - m, m = min(r), so no intermediate exceeds |p|: p / r overflows
// float for a radius of 1e-30 (found by sdfc fuzz, seed 6).
template <typename T> T ellipsoid(V3<T> p, V3<T> r) {
  T m = min_(r.x, min_(r.y, r.z));
  return length(p * (V3<T>(m) / r)) - m;
}

template <typename T> T octahedron(V3<T> p, T s) {
  p = vabs(p);
  T m = p.x + p.y + p.z - s;
  V3<T> q;
  if (T(3) * p.x < m) q = p;
  else if (T(3) * p.y < m) q = V3<T>(p.y, p.z, p.x);
  else if (T(3) * p.z < m) q = V3<T>(p.z, p.x, p.y);
  else return m * lit<T>(0.57735026918962573);  // 1/sqrt(3), rounded down in float: never over 1-Lipschitz
  T k = clamp(lit<T>(0.5) * (q.z - q.y + s), T(0), s);
  return length(V3<T>(q.x, q.y - s + k, q.z - k));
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

template <typename T> T smin(int kernel, T a, T b, T k) {
  switch (kernel) {
    case 1: return smin_cubic(a, b, k);
    case 2: return smin_exponential(a, b, k);
    default: return smin_quadratic(a, b, k);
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
  return length(vmax(o, T(0)));
}
template <typename T> bool cull_visits(V3<T> p, V3<T> lo, V3<T> hi, T growth, T best, T reach) {
  return growth * box_distance(p, lo, hi) <= max_(best + reach, T(0));
}

}  // namespace sdfc::cpu
