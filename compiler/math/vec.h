#pragma once
// GLSL-like vectors and the vector functions the CPU bodies of the kinds (compiler/kinds/) are
// written in, generic over float, double, Dual and Coloured, with GLSL's built-in semantics, so that
// a CPU body can spell its GLSL twin operation for operation.
#include <limits>

#include "math/scalar.h"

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
// (kinds/common.cpp). cpu::length stays GLSL's built-in, for the full shader's twin.
template <typename T> T sdf_length(V3<T> v) {
  T l = length(v);
  return l < lit<T>(0x1p62) ? l : min_(length(v * lit<T>(0x1p-66)) * lit<T>(0x1p66), largest<T>());
}
template <typename T> T sdf_length(V2<T> v) {
  T l = length(v);
  return l < lit<T>(0x1p62) ? l : min_(length(v * lit<T>(0x1p-66)) * lit<T>(0x1p66), largest<T>());
}

}  // namespace sdfc::cpu
