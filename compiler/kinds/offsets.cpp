// The nodes that keep the child's point and change its value: round and onion offset the distance,
// color paints the child (spec/nodes.md, "Colour").
#include "kinds/kind_api.h"

namespace sdfc {

using namespace fields;
using namespace bounds_rules;
using namespace cpu;

namespace {

struct RoundBody {
  template <typename T> static auto from_child(const Args<T>& a) {
    return [r = a.f("radius")](V3<T>, T d) { return d - r; };
  }
};
struct OnionBody {
  template <typename T> static auto from_child(const Args<T>& a) {
    return [t = a.f("thickness")](V3<T>, T d) { return abs_(d) - t; };
  }
};

// The value before the child: the order the recursive emitter's `shape(..) + " - " + value(..)` was
// evaluated in by g++ (the goldens keep it).
Task<std::string> emit_round(KindEmitter& w, std::string p) {
  std::string r = w.arg("radius");
  std::string d = co_await w.child(0, p);
  co_return w.dist(d + " - " + r);
}
Task<std::string> emit_onion(KindEmitter& w, std::string p) {
  std::string t = w.arg("thickness");
  std::string d = co_await w.child(0, p);
  co_return w.dist("abs(" + d + ") - " + t);
}

// round: child - r; onion: |child| - t, and outside the box the child is positive, so both are the
// child minus a constant: the box grows by r / growth.
Bounds offset_bounds(const BoundsInput& in) {
  const Bounds& c = in.kids[0];
  double r = size_of(in, 0);
  if (r == 0 || c.empty) return c;
  return c.inflated(r / c.growth);
}

}  // namespace

SDFC_KIND(Round, "round", 19);
template <> NodeKind define_kind<KindId::Round>() {
  NodeKind k{KindId::Round, "round", Category::DistanceOffset, "grows the child by radius, rounding edges", "child(p) - radius",
             Exactness::ExactIfChildrenExact, "exact outside when the child is exact", {flt("radius", kNonNegative, "offset"), child()}};
  k.bounds = offset_bounds;
  k.bounds_doc = "the child's box grown by radius / growth";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<RoundBody>(Form::Map);
  k.glsl = glsl_emit(emit_round);
  return k;
}

SDFC_KIND(Onion, "onion", 20);
template <> NodeKind define_kind<KindId::Onion>() {
  NodeKind k{KindId::Onion, "onion", Category::DistanceOffset, "a shell of the child's surface", "abs(child(p)) - thickness",
             Exactness::ExactIfChildrenExact, "", {flt("thickness", kNonNegative, "half the shell thickness"), child()}};
  k.bounds = offset_bounds;
  k.bounds_doc = "the child's box grown by thickness / growth";
  k.tolerance = tolerance_keeps_point;
  k.cpu = cpu_body<OnionBody>(Form::Map);
  k.glsl = glsl_emit(emit_onion);
  return k;
}

// ---- color
namespace {

// The distance is the child's; the colour is the node's own, over any colour inside the child. Any
// node's "color" member is this node around it (ir/lower.cpp).
struct ColorBody {
  template <typename T> static auto from_child(const Args<T>& a) {
    return [rgb = a.values("color").data()](V3<T>, T d) {
      paint(d, rgb);
      return d;
    };
  }
};

Task<std::string> emit_color(KindEmitter& w, std::string p) {
  std::string d = co_await w.child(0, p);
  w.set_colour(w.arg("color"));  // over the child's colour
  co_return d;
}

Bounds child_bounds(const BoundsInput& in) { return in.kids[0]; }  // the child's own field

}  // namespace

SDFC_KIND(Color, "color", 43);
template <> NodeKind define_kind<KindId::Color>() {
  NodeKind k{KindId::Color, "color", Category::Colour, "paints the child one colour",
             "child(p); colour: the given colour, over any colour inside the child", Exactness::ExactIfChildrenExact, "",
             {vec("color", kColour, "linear RGB albedo, each component in [0, 1]"), child()}};
  k.colour_args = {"color"};
  k.bounds = child_bounds;
  k.bounds_doc = "the child's box";
  k.tolerance = tolerance_keeps_point;
  k.placement = FactorPlacement::PassesThrough;  // the child's value as it is
  k.cpu = cpu_body<ColorBody>(Form::Map);
  k.glsl = glsl_emit(emit_color);
  return k;
}

}  // namespace sdfc
