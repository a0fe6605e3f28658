// The rigid and uniform maps of the point: translate, rotate, scale. Each hands its child the mapped
// point; scale also scales the child's value back.
#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using namespace cpu;
using V3d = cpu::V3<double>;

// ---- translate
namespace {

struct TranslateBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    return [o = a.v3("offset")](V3<T> x) { return x - o; };
  }
};

// `precise` where the target has it (GLSL 4.00 and up): without it a compiler may fold the offset
// into the child's own constants, (p - o) - c as p - (o + c), rounding them at the offset's magnitude
// (llvmpipe: a capped torus translated by 5000 on z, 1.5e-4 off at its arc's end, 18 times its
// budget; issue 26). GLSL ES 3.00 has no `precise`.
Task<std::string> emit_translate(KindEmitter& w, std::string p) {
  const std::string q = p + " - " + w.arg("offset");
  if (!w.has_precise()) co_return co_await w.child(0, w.point(q));
  const std::string name = w.fresh("p");
  w.statement("precise vec3 " + name + " = " + q + ";");
  co_return co_await w.child(0, name);
}

void translate_tolerance(ToleranceSite& s, std::size_t) {
  V3d to = s.q - s.args->v3("offset");
  s.m = 1.0 + ToleranceSite::max_abs(to);
  s.branch(0, to);
}

Bounds translate_bounds(const BoundsInput& in) { return shifted(in.kids[0], in.args[0]); }

}  // namespace

SDFC_KIND(Translate, "translate", 16);
template <> NodeKind define_kind<KindId::Translate>() {
  NodeKind k{KindId::Translate, "translate", Category::Transform, "moves the child by offset", "child(p - offset)",
             Exactness::ExactIfChildrenExact, "", {vec("offset", kAny, "displacement"), child()}};
  k.bounds = translate_bounds;
  k.bounds_doc = "the child's box moved by the offset's range";
  k.tolerance = translate_tolerance;
  k.placement = FactorPlacement::PassesThrough;
  k.cpu = cpu_body<TranslateBody>(Form::Map);
  k.glsl = glsl_emit(emit_translate);
  return k;
}

// ---- rotate
namespace {

// Lowering makes the matrix of axis and angle, or of euler (ir/lower.cpp), applied to the point:
// column-major, as GLSL: (M * q).x = c[0]*q.x + c[3]*q.y + c[6]*q.z.
struct RotateBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    const auto& m = a.values("matrix");
    std::array<T, 9> c;
    for (std::size_t i = 0; i < 9; ++i) c[i] = T(m[i]);
    return [c](V3<T> x) {
      return V3<T>(c[0] * x.x + c[3] * x.y + c[6] * x.z, c[1] * x.x + c[4] * x.y + c[7] * x.z, c[2] * x.x + c[5] * x.y + c[8] * x.z);
    };
  }
};

Task<std::string> emit_rotate(KindEmitter& w, std::string p) { co_return co_await w.child(0, w.point(w.arg("matrix") + " * " + p)); }

void rotate_tolerance(ToleranceSite& s, std::size_t) {
  const auto& k = s.args->values("matrix");
  const V3d& q = s.q;
  V3d to(k[0] * q.x + k[3] * q.y + k[6] * q.z, k[1] * q.x + k[4] * q.y + k[7] * q.z, k[2] * q.x + k[5] * q.y + k[8] * q.z);
  s.m = 1.0 + s.mq;
  s.sens = 6.0 * (1.0 + s.mq);
  s.child_orient |= 8;
  s.branch(0, to);
}

// child(M p) with M orthonormal: the node's box holds the child's box turned by M^T. A constant M
// turns the eight corners; a param-driven rotation can turn the box any way about the origin, so the
// box becomes the cube around the ball through its farthest corner.
Bounds rotate_bounds(const BoundsInput& in) {
  const Bounds& c = in.kids[0];
  if (c.empty) return c;
  if (!c.bounded_all()) return Bounds::unbounded();
  Bounds b;
  b.growth = c.growth;
  if (in.arg_const[0]) {
    b.lo = {kInf, kInf, kInf};
    b.hi = {-kInf, -kInf, -kInf};
    for (int corner = 0; corner < 8; ++corner) {
      double q[3];
      for (int a = 0; a < 3; ++a) q[a] = (corner >> a) & 1 ? c.hi[a] : c.lo[a];
      for (int row = 0; row < 3; ++row) {
        // (M^T q)[row] = sum over a of M[a][row] q[a]; column-major: M[a][row] is element row * 3 + a.
        double v = 0;
        for (int a = 0; a < 3; ++a) v += in.args[0][static_cast<std::size_t>(row * 3 + a)].lo * q[a];
        b.lo[row] = std::min(b.lo[row], v);
        b.hi[row] = std::max(b.hi[row], v);
      }
    }
    // The turned corners were computed in double: a few ulps of room.
    return b.inflated(1e-12 * (1 + std::max({c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]})));
  }
  double r = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double s = 0;
    for (int a = 0; a < 3; ++a) {
      double v = (corner >> a) & 1 ? c.hi[a] : c.lo[a];
      s += v * v;
    }
    r = std::max(r, std::sqrt(s));
  }
  b.lo = {-r, -r, -r};
  b.hi = {r, r, r};
  return b;
}

}  // namespace

SDFC_KIND(Rotate, "rotate", 17);
template <> NodeKind define_kind<KindId::Rotate>() {
  NodeKind k{KindId::Rotate, "rotate", Category::Transform, "rotates the child: give axis and angle, or euler",
             "child(transpose(R) * p); euler applies x, then y, then z (R = Rz*Ry*Rx)", Exactness::ExactIfChildrenExact, "",
             {{"axis", FieldType::Vec3, false, {}, kAny, {}, {}, 0, "rotation axis, any non-zero length"},
              {"angle", FieldType::Float, false, {}, kAny, {}, {}, 0, "degrees, counter-clockwise about axis"},
              {"euler", FieldType::Vec3, false, {}, kAny, {}, {}, 0, "degrees about x, y and z"},
              child()}};
  k.forms = {{"axis", "angle"}, {"euler"}};
  k.ir_args = {"matrix"};
  k.ir_args_set = true;
  k.bounds = rotate_bounds;
  k.bounds_doc = "the turned corners' box (a param angle: the cube around the farthest corner's ball)";
  k.tolerance = rotate_tolerance;
  k.placement = FactorPlacement::PassesThrough;
  k.cpu = cpu_body<RotateBody>(Form::Map);
  k.glsl = glsl_emit(emit_rotate);
  return k;
}

// ---- scale
namespace {

// The child's point and the value saturate at the largest float where they overflow (issue 26:
// scale 1e-6 at x = 1e33 made p / s = 1e39, and inf - inf inside a child is NaN), exactly as the
// shader clamps them: where finite, the same bits. The saturated point is the nearest point of the
// box of floats, no farther than p / s from any surface inside that box (clamping each coordinate
// projects onto the box), so s times the child's value there never overestimates (a stretch's stays
// within its factor); a value past the largest float is the largest float, below it (spec/nodes.md,
// `scale`).
struct ScaleBody {
  template <typename T> static auto to_child(const Args<T>& a) {
    return [s = a.f("factor")](V3<T> x) { return vsaturate(x / s); };
  }
  template <typename T> static auto from_child(const Args<T>& a) {
    return [s = a.f("factor")](V3<T>, T d) { return saturate(d * s); };
  }
};

Task<std::string> emit_scale(KindEmitter& w, std::string p) {
  std::string s = w.arg("factor");
  std::string d = co_await w.child(0, w.point(glsl_saturated(p + " / " + s)));
  co_return w.dist(glsl_saturated(d + " * " + s));
}

void scale_tolerance(ToleranceSite& s, std::size_t) {
  double f = s.args->f("factor");
  s.sens = f != 0.0 ? 3.0 * (1.0 + s.mq) / std::fabs(f) : 0.0;
  s.moved_scale = f != 0.0 ? 1.0 / std::fabs(f) : 0.0;
  s.branch(0, s.q / f, std::fabs(f));
}

// s * child(p / s) >= s * growth * distance(p / s, box) = growth * distance(p, s box), for every s in
// the factor's range (positive): the hull of the box scaled by both ends.
Bounds scale_bounds(const BoundsInput& in) { return scaled(in.kids[0], {in.args[0][0], in.args[0][0], in.args[0][0]}); }

}  // namespace

SDFC_KIND(Scale, "scale", 18);
template <> NodeKind define_kind<KindId::Scale>() {
  NodeKind k{KindId::Scale, "scale", Category::Transform, "uniform scale, distance corrected", "child(p / factor) * factor",
             Exactness::ExactIfChildrenExact, "", {flt("factor", kScaleFactor, "scale factor"), child()}};
  k.bounds = scale_bounds;
  k.bounds_doc = "the child's box scaled by both ends of the factor's range";
  k.tolerance = scale_tolerance;
  k.placement = FactorPlacement::PassesThrough;  // s * child(p / s): a positive scaling of the value
  k.cpu = cpu_body<ScaleBody>(Form::Map);
  k.glsl = glsl_emit(emit_scale);
  return k;
}

}  // namespace sdfc
