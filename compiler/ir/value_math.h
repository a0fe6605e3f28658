#pragma once
// The meaning of the IR's value ops, written once and used twice: by constant folding (in double)
// and by the CPU evaluator (in float or double). The GLSL spelling in glsl/emit.cpp computes the same
// formulas; keep the three in step.
#include <algorithm>
#include <cmath>
#include <vector>

#include "ir/ir.h"

namespace sdfc {

// An angle in degrees brought into (-360, 360) before it is turned into radians: sin and cos of
// 1e6 degrees in float read 17453.293 radians, whose float ulp (0.002) is already a visible turn.
// In double the reduction is fmod, which is exact (lowering reduces constant angles so, before they
// are rounded to float: ir/lower.cpp). In float it is GLSL's mod(x, 360.0) = x - 360 * floor(x / 360),
// as the shader's sdfc_rotation_axis_angle spells it: exact below 2^27 (360 * floor(x / 360) is a
// float there and the difference is exact), and a value in [0, 360) or a turn off it.
inline double reduce_degrees(double degrees) { return std::fmod(degrees, 360.0); }
inline float reduce_degrees(float degrees) { return degrees - 360.0f * std::floor(degrees / 360.0f); }

// sin and cos of an angle in degrees, exact at multiples of 90 degrees (cos(radians(90)) is 6e-17,
// which would leave a quarter turn a hair off the axis-aligned result users expect).
template <typename T>
void degree_sincos(T degrees, T& s, T& c) {
  degrees = reduce_degrees(degrees);
  T quarter = degrees / T(90);
  if (quarter == std::floor(quarter) && std::fabs(quarter) < T(1e6)) {
    long q = static_cast<long>(quarter) % 4;
    if (q < 0) q += 4;
    static const T sines[4] = {T(0), T(1), T(0), T(-1)};
    s = sines[q];
    c = sines[(q + 1) % 4];
    return;
  }
  T radians = degrees * T(0.017453292519943295);
  s = std::sin(radians);
  c = std::cos(radians);
}

// v / |v|, scaled by the largest component first so that tiny vectors (1e-30) do not underflow
// to a zero length in float; the zero vector gives (0, 1, 0). Found by sdfc fuzz (seed 164: a plane
// normal of (0, -1e-30, 0) flipped to (0, 1, 0) in float).
template <typename T>
void safe_normalize(const T* v, T* out) {
  T m = std::max(std::fabs(v[0]), std::max(std::fabs(v[1]), std::fabs(v[2])));
  if (!(m > T(0))) {
    out[0] = T(0), out[1] = T(1), out[2] = T(0);
    return;
  }
  T x = v[0] / m, y = v[1] / m, z = v[2] / m;
  T len = std::sqrt(x * x + y * y + z * z);
  out[0] = x / len, out[1] = y / len, out[2] = z / len;
}

template <typename T>
std::vector<T> rotation_axis_angle(const T* axis, T degrees) {
  // The matrix applied to points, M = R(axis, -angle) = transpose(R), so the child turns by +angle.
  T k[3];
  safe_normalize(axis, k);
  T kx = k[0], ky = k[1], kz = k[2];
  T c, s;
  degree_sincos(degrees, s, c);
  T t = T(1) - c;
  // Column-major, as GLSL's mat3 constructor takes it.
  return {c + t * kx * kx,      -s * kz + t * ky * kx, s * ky + t * kz * kx,
          s * kz + t * kx * ky, c + t * ky * ky,       -s * kx + t * kz * ky,
          -s * ky + t * kx * kz, s * kx + t * ky * kz, c + t * kz * kz};
}

template <typename T>
std::vector<T> mat3_mul(const std::vector<T>& a, const std::vector<T>& b) {
  std::vector<T> c(9);
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row)
      c[col * 3 + row] = a[0 * 3 + row] * b[col * 3 + 0] + a[1 * 3 + row] * b[col * 3 + 1] + a[2 * 3 + row] * b[col * 3 + 2];
  return c;
}

template <typename T>
std::vector<T> rotation_euler(const T* degrees) {
  // R = Rz * Ry * Rx, so the point matrix is Mx * My * Mz.
  const T x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
  return mat3_mul(mat3_mul(rotation_axis_angle(x, degrees[0]), rotation_axis_angle(y, degrees[1])),
                  rotation_axis_angle(z, degrees[2]));
}

// Applies a non-constant value op to evaluated operands.
template <typename T>
std::vector<T> apply_value_op(ValueOp op, const std::vector<const std::vector<T>*>& a) {
  switch (op) {
    case ValueOp::MakeVec3: return {(*a[0])[0], (*a[1])[0], (*a[2])[0]};
    case ValueOp::Add:
    case ValueOp::Mul: {
      const auto& x = *a[0];
      const auto& y = *a[1];
      std::size_t n = std::max(x.size(), y.size());
      std::vector<T> r(n);
      for (std::size_t i = 0; i < n; ++i) {
        T xi = x[x.size() == 1 ? 0 : i], yi = y[y.size() == 1 ? 0 : i];
        r[i] = op == ValueOp::Add ? xi + yi : xi * yi;
      }
      return r;
    }
    case ValueOp::Normalize: {
      std::vector<T> r(3);
      safe_normalize(a[0]->data(), r.data());
      return r;
    }
    case ValueOp::MatMul: return mat3_mul(*a[0], *a[1]);
    case ValueOp::RotAxisAngle: return rotation_axis_angle(a[0]->data(), (*a[1])[0]);
    case ValueOp::RotEuler: return rotation_euler(a[0]->data());
    case ValueOp::SinCosDegrees: {
      T s, c;
      degree_sincos((*a[0])[0], s, c);
      return {s, c, T(0)};
    }
    case ValueOp::Const:
    case ValueOp::Uniform: break;
  }
  throw InternalError("apply_value_op on a leaf");
}

}  // namespace sdfc
