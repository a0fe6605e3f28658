#pragma once
// The "structured" variant of the one-source prototype: copies of four bodies from
// compiler/eval/kinds_cpu.h (sdf_length, sphere, box, capped_cone, octahedron) with every `?:` on a
// traced value spelled select_(c, a, b) and every early return spelled branch_(c, then, else), so
// that the Expr tracer can record them in one run (expr.h, Mode::Structured). On float, double and
// Dual, select_ is the ternary and branch_ the if it replaces: the same value (one_source.cpp checks
// it bit for bit against the originals). The edits are marked "was:"; sdf_length is sdf_length_s
// here, since argument-dependent lookup would find cpu::sdf_length beside it.
#include "expr.h"

namespace onesource::structured {

// Declared here, so that ordinary lookup finds cpu's templates before onesource's Expr overloads
// (which argument-dependent lookup adds for Expr).
using sdfc::cpu::abs_, sdfc::cpu::clamp, sdfc::cpu::clamp_, sdfc::cpu::dot, sdfc::cpu::largest, sdfc::cpu::length,
    sdfc::cpu::lit, sdfc::cpu::max_, sdfc::cpu::min_, sdfc::cpu::saturate, sdfc::cpu::sqrt_, sdfc::cpu::V2, sdfc::cpu::V3,
    sdfc::cpu::vabs, sdfc::cpu::vmax;

template <typename T> T select_(bool c, T a, T b) { return c ? a : b; }
template <typename F, typename G> auto branch_(bool c, F then_body, G else_body) { return c ? then_body() : else_body(); }
template <typename T> V3<T> vselect(bool c, V3<T> a, V3<T> b) { return c ? a : b; }
inline V3<Expr> vselect(ExprBool c, V3<Expr> a, V3<Expr> b) {
  return {select_(c, a.x, b.x), select_(c, a.y, b.y), select_(c, a.z, b.z)};
}

template <typename T> T sdf_length_s(V3<T> v) {
  T l = length(v);
  // was: l < 2^62 ? l : min_(...)
  return select_(l < lit<T>(0x1p62), l, min_(length(v * lit<T>(0x1p-66)) * lit<T>(0x1p66), largest<T>()));
}
template <typename T> T sdf_length_s(V2<T> v) {
  T l = length(v);
  return select_(l < lit<T>(0x1p62), l, min_(length(v * lit<T>(0x1p-66)) * lit<T>(0x1p66), largest<T>()));
}

template <typename T> T sphere(V3<T> p, T r) { return sdf_length_s(p) - r; }

template <typename T> T box(V3<T> p, V3<T> b) {
  V3<T> q = vabs(p) - b;
  return sdf_length_s(vmax(q, T(0))) + min_(max_(q.x, max_(q.y, q.z)), T(0));
}

template <typename T> T capped_cone(V3<T> p, T h, T r1, T r2) {
  V2<T> q(sdf_length_s(V2<T>(p.x, p.z)), p.y);
  V2<T> k1(r2, h);
  V2<T> k2(r2 - r1, T(2) * h);
  V2<T> ca(q.x - min_(q.x, select_(q.y < T(0), r1, r2)), abs_(q.y) - h);  // was: q.y < 0 ? r1 : r2
  T kk = dot(k2, k2);
  // was: kk > 0 ? clamp(...) : 0 (the division by kk = 0 is now taken, and not picked)
  V2<T> cb = q - k1 + k2 * select_(kk > T(0), clamp(dot(k1 - q, k2) / kk, T(0), T(1)), T(0));
  T s = select_(cb.x < T(0) && ca.y < T(0), T(-1), T(1));
  T dd = min_(dot(ca, ca), dot(cb, cb));
  // was: if (dd < 2^124) return s * sqrt_(dd); ...
  return branch_(
      dd < lit<T>(0x1p124), [&] { return s * sqrt_(dd); },
      [&] {
        V2<T> sa = ca * lit<T>(0x1p-66), sb = cb * lit<T>(0x1p-66);
        return s * min_(sqrt_(min_(dot(sa, sa), dot(sb, sb))) * lit<T>(0x1p66), largest<T>());
      });
}

// was: an if/else-if chain assigning q, its last else returning. Rewritten: the three tests first,
// q picked by selects, one branch for the return.
template <typename T> T octahedron(V3<T> p, T s) {
  p = vabs(p);
  const T h = lit<T>(0.5);
  T mh = p.x * h + p.y * h + p.z * h - s * h;
  auto in_x = lit<T>(1.5) * p.x < mh, in_y = lit<T>(1.5) * p.y < mh, in_z = lit<T>(1.5) * p.z < mh;
  V3<T> q = vselect(in_x, p, vselect(in_y, V3<T>(p.y, p.z, p.x), V3<T>(p.z, p.x, p.y)));
  return branch_(
      in_x || in_y || in_z,
      [&] {
        T k = clamp(lit<T>(0.5) * (q.z - q.y + s), T(0), s);
        return sdf_length_s(V3<T>(q.x, q.y - s + k, q.z - k));
      },
      [&] { return saturate(mh * lit<T>(0.57735026918962573) * T(2)); });
}

}  // namespace onesource::structured
