// The folds of space: mirror symmetry and repetition. Each hands its child the folded point; the
// tolerance hooks say where a fold's planes and cell borders are, which the check's float point may
// fall on either side of (check/tolerance.cpp).
#include <algorithm>

#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using namespace cpu;
using V3d = cpu::V3<double>;

// ---- mirror
namespace {

struct MirrorBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    return [o = a.v3("offset"), axes = a.attr("axes")](V3<T> x) {
      V3<T> r = x;
      for (int i = 0; i < 3; ++i)
        if (axes & (1 << i)) r[i] = abs_(r[i] - o[i]) + o[i];
      return r;
    };
  }
};

Task<std::string> emit_mirror(KindEmitter& w, std::string p) {
  const bool zero = w.arg_is("offset", {0, 0, 0});
  std::string o = zero ? "" : w.arg("offset");
  const int axes = w.attr("axes");
  std::string comps[3];
  for (int a = 0; a < 3; ++a) {
    std::string c = p + "." + "xyz"[a];
    if (!(axes & (1 << a))) comps[a] = c;
    else if (zero) comps[a] = "abs(" + c + ")";  // abs(x - 0) + 0 is abs(x), bit for bit
    else comps[a] = "abs(" + c + " - " + o + "." + "xyz"[a] + ") + " + o + "." + "xyz"[a];
  }
  co_return co_await w.child(0, w.point("vec3(" + comps[0] + ", " + comps[1] + ", " + comps[2] + ")"));
}

void mirror_tolerance(ToleranceSite& s, std::size_t) {
  V3d o = s.args->v3("offset"), to = s.q;
  const int axes = s.args->attr("axes");
  for (int a = 0; a < 3; ++a)
    if (axes & (1 << a)) {
      s.to_locus[a] = std::fabs(to[a] - o[a]);
      if (to[a] - o[a] < 0.0) s.child_orient ^= static_cast<std::uint8_t>(1 << a);
      to[a] = std::fabs(to[a] - o[a]) + o[a];
    }
  s.branch(0, to);
}

// p.a = |p.a - o| + o evaluates the child at q.a >= o only, where the distance to the box equals
// the distance to the box clipped to [o, inf) on a, and the node is that clipped box and its mirror
// image. An offset that is a param takes the hull over its range.
Bounds mirror_bounds(const BoundsInput& in) {
  Bounds b = in.kids[0];
  if (b.empty) return b;
  for (int a = 0; a < 3; ++a) {
    if (!(in.attrs[0] & (1 << a))) continue;
    const Interval& o = in.args[0][static_cast<std::size_t>(a)];
    if (!std::isfinite(o.lo) || !std::isfinite(o.hi) || !std::isfinite(b.hi[a])) {
      b.lo[a] = -kInf, b.hi[a] = kInf;
      continue;
    }
    double top = std::max(b.hi[a], o.hi);  // the clipped box's top, for the largest offset
    b.lo[a] = 2 * o.lo - std::max(b.hi[a], o.lo);  // its mirror image's bottom, for the smallest
    b.hi[a] = top;
  }
  return b;
}

}  // namespace

SDFC_KIND(Mirror, "mirror", 21);
template <> NodeKind define_kind<KindId::Mirror>() {
  NodeKind k{KindId::Mirror, "mirror", Category::Fold, "mirror symmetry: the child's part on the positive side of each plane, reflected",
             "for each axis a in axes: p.a = abs(p.a - offset.a) + offset.a", Exactness::ExactIfChildrenExact,
             "exact when the child lies on the positive side of each plane; a bound otherwise",
             {{"axes", FieldType::Axes, true, {}, {}, {}, {}, 0, "which axes to mirror: a non-empty subset of \"xyz\""},
              vec_opt("offset", {0, 0, 0}, kAny, "a point on each mirror plane"), child()}};
  k.ir_attrs = {"axes"};
  k.bounds = mirror_bounds;
  k.bounds_doc = "the child's box clipped to the kept side and its mirror image";
  k.tolerance = mirror_tolerance;
  k.placement = FactorPlacement::PassesThrough;  // the child at a folded point, its value as it is
  k.cpu = cpu_body<MirrorBody>(Form::Map);
  k.glsl = glsl_emit(emit_mirror);
  return k;
}

// ---- repeat
namespace {

template <typename T> T repeat_axis(T x, T c) {
  if (!(c > T(0))) return x;
  return mod(x + lit<T>(0.5) * c, c) - lit<T>(0.5) * c;
}

struct RepeatBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    return [c = a.v3("period")](V3<T> x) { return V3<T>(repeat_axis(x.x, c.x), repeat_axis(x.y, c.y), repeat_axis(x.z, c.z)); };
  }
};

Task<std::string> emit_repeat(KindEmitter& w, std::string p) { co_return co_await w.child(0, w.point(w.call("sdfc_repeat", p))); }

void repeat_tolerance(ToleranceSite& s, std::size_t) {
  const V3d p = s.args->v3("period"), &q = s.q;
  s.period = p;
  for (int a = 0; a < 3; ++a)
    if (p[a] > 0.0) s.to_locus[a] = 0.5 * p[a] - std::fabs(repeat_axis(q[a], p[a]));
  s.branch(0, V3d(repeat_axis(q.x, p.x), repeat_axis(q.y, p.y), repeat_axis(q.z, p.z)));
}

// Repeated axes (any period above 0 in the range) are unbounded; the others keep the child's box.
Bounds repeat_bounds(const BoundsInput& in) {
  Bounds b = in.kids[0];
  if (b.empty) return b;
  for (int a = 0; a < 3; ++a)
    if (in.args[0][static_cast<std::size_t>(a)].hi > 0) b.lo[a] = -kInf, b.hi[a] = kInf;
  return b;
}

}  // namespace

SDFC_KIND(Repeat, "repeat", 22);
template <> NodeKind define_kind<KindId::Repeat>() {
  NodeKind k{KindId::Repeat, "repeat", Category::Fold, "infinite repetition with a period per axis",
             "q.a = mod(p.a + period.a/2, period.a) - period.a/2 where period.a > 0; period 0 leaves the axis alone",
             Exactness::Bound, "exact while the child is symmetric and fits in its cell; a bound otherwise",
             {vec("period", kPeriod, "cell size per axis; 0 = not repeated"), child()}};
  k.bounds = repeat_bounds;
  k.bounds_doc = "unbounded on repeated axes, the child's box on the others";
  k.tolerance = repeat_tolerance;
  k.placement = FactorPlacement::PassesThrough;  // the child at a folded point, its value as it is
  k.cpu = cpu_body<RepeatBody>(Form::Map);
  k.glsl = glsl_emit(emit_repeat, {{"sdfc_repeat", {}, R"(// Floor-based mod, per axis; a period of 0 leaves that axis alone.
float sdfc_repeat_axis(float x, float c) {
  return c > 0.0 ? mod(x + 0.5 * c, c) - 0.5 * c : x;
}
vec3 sdfc_repeat(vec3 p, vec3 c) {
  return vec3(sdfc_repeat_axis(p.x, c.x), sdfc_repeat_axis(p.y, c.y), sdfc_repeat_axis(p.z, c.z));
})"}});
  return k;
}

// ---- repeat_finite
namespace {

template <typename T> T repeat_finite_axis(T x, T s, T n) {
  if (!(s > T(0))) return x;
  T shifted = x + s * ((n - T(1)) * lit<T>(0.5));
  T index = clamp(floor_(shifted / s + lit<T>(0.5)), T(0), n - T(1));
  return shifted - s * index;
}

struct RepeatFiniteBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    return [s = a.v3("period"), c = a.v3("count")](V3<T> x) {
      return V3<T>(repeat_finite_axis(x.x, s.x, c.x), repeat_finite_axis(x.y, s.y, c.y), repeat_finite_axis(x.z, s.z, c.z));
    };
  }
};

Task<std::string> emit_repeat_finite(KindEmitter& w, std::string p) {
  co_return co_await w.child(0, w.point(w.call("sdfc_repeat_finite", p)));
}

void repeat_finite_tolerance(ToleranceSite& t, std::size_t) {
  const V3d s = t.args->v3("period"), k = t.args->v3("count"), &q = t.q;
  // Borders between the k cells lie within (k - 1) s / 2 of 0; past them the fold is a shift.
  for (int a = 0; a < 3; ++a) {
    t.period[a] = k[a] >= 2.0 ? s[a] : 0.0;
    t.span[a] = 0.5 * (k[a] - 1.0) * s[a];
    if (t.period[a] > 0.0) {  // the borders: x = (j - 1/2) s, j = 1 .. k - 1, x = q + s (k - 1) / 2
      double x = q[a] + t.span[a];
      double j = std::clamp(std::round(x / s[a] + 0.5), 1.0, k[a] - 1.0);
      t.to_locus[a] = std::fabs(x - (j - 0.5) * s[a]);
    }
  }
  t.branch(0, V3d(repeat_finite_axis(q.x, s.x, k.x), repeat_finite_axis(q.y, s.y, k.y), repeat_finite_axis(q.z, s.z, k.z)));
}

// The child at the cell centres s * (i - (n - 1) / 2): the box widens by s (n - 1) / 2 on each side.
Bounds repeat_finite_bounds(const BoundsInput& in) {
  Bounds b = in.kids[0];
  if (b.empty) return b;
  for (int a = 0; a < 3; ++a) {
    double s = std::max(0.0, in.args[0][static_cast<std::size_t>(a)].hi);
    double n = in.args[1][static_cast<std::size_t>(a)].hi;
    double w = s * (n - 1) / 2;
    if (std::isnan(w)) w = kInf;
    b.lo[a] -= w, b.hi[a] += w;
  }
  return b;
}

}  // namespace

SDFC_KIND(RepeatFinite, "repeat_finite", 23);
template <> NodeKind define_kind<KindId::RepeatFinite>() {
  NodeKind k{KindId::RepeatFinite, "repeat_finite", Category::Fold, "count copies per axis, centred on the origin",
             "s = period; n = count; x = p + s*(n-1)/2; q = x - s*clamp(round(x/s), 0, n-1)", Exactness::Bound,
             "exact while the child is symmetric and fits in its cell; a bound otherwise",
             {vec("period", kPeriod, "spacing per axis; 0 = not repeated"),
              {"count", FieldType::CountVec3, false, {1, 1, 1}, Range{1.0, 100000.0}, {}, {}, 0, "copies per axis"},
              child()}};
  k.bounds = repeat_finite_bounds;
  k.bounds_doc = "the child's box widened by period * (count - 1) / 2";
  k.tolerance = repeat_finite_tolerance;
  k.placement = FactorPlacement::PassesThrough;  // the child at a folded point, its value as it is
  k.cpu = cpu_body<RepeatFiniteBody>(Form::Map);
  k.glsl = glsl_emit(emit_repeat_finite, {{"sdfc_repeat_finite", {}, R"(// n copies spaced s apart, centred on 0; floor(x + 0.5) because GLSL leaves round() ties open.
float sdfc_repeat_finite_axis(float x, float s, float n) {
  if (!(s > 0.0)) return x;
  float shifted = x + s * ((n - 1.0) * 0.5);
  return shifted - s * clamp(floor(shifted / s + 0.5), 0.0, n - 1.0);
}
vec3 sdfc_repeat_finite(vec3 p, vec3 s, vec3 n) {
  return vec3(sdfc_repeat_finite_axis(p.x, s.x, n.x), sdfc_repeat_finite_axis(p.y, s.y, n.y),
              sdfc_repeat_finite_axis(p.z, s.z, n.z));
})"}});
  return k;
}

}  // namespace sdfc
