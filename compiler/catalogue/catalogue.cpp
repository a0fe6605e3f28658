#include "catalogue/catalogue.h"

#include <map>

#include "support/diagnostics.h"
#include "support/float_format.h"

namespace sdfc {

const char* category_name(Category c) {
  switch (c) {
    case Category::Primitive: return "primitive";
    case Category::Boolean: return "boolean";
    case Category::SmoothBlend: return "smooth blend";
    case Category::Transform: return "transform";
    case Category::DistanceOffset: return "distance offset";
    case Category::Fold: return "fold";
    case Category::Instances: return "instances";
    case Category::Iterate: return "iteration";
  }
  return "?";
}

const char* field_type_name(FieldType t) {
  switch (t) {
    case FieldType::Float: return "float";
    case FieldType::Vec3: return "vec3";
    case FieldType::Count: return "count";
    case FieldType::CountVec3: return "count vec3";
    case FieldType::Axes: return "axes";
    case FieldType::Enum: return "enum";
    case FieldType::Node: return "node";
    case FieldType::NodeList: return "node list";
    case FieldType::ArrayParam: return "vec3_array param";
  }
  return "?";
}

const char* exactness_name(Exactness e) {
  switch (e) {
    case Exactness::Exact: return "exact";
    case Exactness::Bound: return "bound";
    case Exactness::ExactIfChildrenExact: return "exact if children are";
  }
  return "?";
}

std::string Range::describe() const {
  bool lo = min != -std::numeric_limits<double>::infinity();
  bool hi = max != std::numeric_limits<double>::infinity();
  std::string s;
  if (lo) s += std::string(min_open ? "> " : ">= ") + shortest_double(min);
  if (lo && hi) s += " and ";
  if (hi) s += "<= " + shortest_double(max);
  if (zero_or_at_least > 0) s = "0 or >= " + shortest_double(zero_or_at_least) + (hi ? " and <= " + shortest_double(max) : "");
  return s.empty() ? "any finite float" : "must be " + s;
}

const FieldSpec* NodeKind::field(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const std::vector<std::string>& kernel_names() {
  static const std::vector<std::string> names = {"quadratic", "cubic", "exponential"};
  return names;
}

namespace {

const Range kNonNegative{0.0};
const Range kPositive{0.0, std::numeric_limits<double>::infinity(), true};
const Range kAny{};
// Scale factors: p / factor must stay a float with room to spare over |p| <= 1e4 (a factor of
// 1.2e-38 overflowed to inf; found by sdfc fuzz, seed 201).
const Range kScaleFactor{1e-6, 1e6};
// Periods: 0 (not repeated) or at least 1e-3, so |p| / period stays below 2^24 across |p| <= 1e4.
const Range kPeriod{0.0, std::numeric_limits<double>::infinity(), false, 1e-3};

FieldSpec flt(std::string name, Range r, std::string doc) {
  return {std::move(name), FieldType::Float, true, {}, r, {}, {}, 0, std::move(doc)};
}
FieldSpec flt_opt(std::string name, double def, Range r, std::string doc) {
  return {std::move(name), FieldType::Float, false, {def}, r, {}, {}, 0, std::move(doc)};
}
FieldSpec vec(std::string name, Range r, std::string doc) {
  return {std::move(name), FieldType::Vec3, true, {}, r, {}, {}, 0, std::move(doc)};
}
FieldSpec vec_opt(std::string name, std::vector<double> def, Range r, std::string doc) {
  return {std::move(name), FieldType::Vec3, false, std::move(def), r, {}, {}, 0, std::move(doc)};
}
FieldSpec child() { return {"child", FieldType::Node, true, {}, {}, {}, {}, 0, "the node transformed"}; }
FieldSpec children(std::size_t min) {
  return {"children", FieldType::NodeList, true, {}, {}, {}, {}, min, "the nodes combined, in order"};
}
FieldSpec kernel() {
  return {"kernel", FieldType::Enum, false, {}, {}, kernel_names(), "quadratic", 0,
          "blend kernel: quadratic (the seed report's), cubic (smoother), exponential"};
}
FieldSpec blend_k() {
  return flt_opt("k", 0.0, kAny, "blend radius in scene units; k <= 0 is exactly the hard operation");
}

// The table is built in parts, one function each, so that no single frame holds every entry's
// temporaries: under AddressSanitizer (no stack slot reuse) one function for all of them needed
// more than a 64 KiB thread stack the first time a small-stack thread looked a kind up.
[[gnu::noinline]] void add_primitives(std::vector<NodeKind>& v) {
  // ---- primitives: centred at the origin; place them with translate/rotate.
  v.push_back({KindId::Sphere, "sphere", Category::Primitive, "a ball", "length(p) - radius",
               Exactness::Exact, "", {flt("radius", kNonNegative, "radius")}});
  v.push_back({KindId::Box, "box", Category::Primitive, "an axis-aligned box",
               "q = abs(p) - half_size; length(max(q,0)) + min(max(q.x,q.y,q.z),0)", Exactness::Exact, "",
               {vec("half_size", kNonNegative, "half the edge lengths")}});
  v.push_back({KindId::RoundBox, "round_box", Category::Primitive, "a box with rounded edges",
               "q = abs(p) - half_size + radius; length(max(q,0)) + min(max(q.x,q.y,q.z),0) - radius",
               Exactness::Exact, "",
               {vec("half_size", kNonNegative, "half the edge lengths, rounding included"),
                flt("radius", kNonNegative, "edge radius, at most the smallest half size")}});
  v.push_back({KindId::Torus, "torus", Category::Primitive, "a ring around the y axis",
               "length(vec2(length(p.xz) - major_radius, p.y)) - minor_radius", Exactness::Exact, "",
               {flt("major_radius", kNonNegative, "radius of the centre circle"),
                flt("minor_radius", kNonNegative, "radius of the tube")}});
  v.push_back({KindId::Capsule, "capsule", Category::Primitive, "a segment from a to b, thickened",
               "h = clamp(dot(p-a,b-a)/dot(b-a,b-a),0,1); length(p-a-(b-a)*h) - radius (a == b: a sphere)",
               Exactness::Exact, "",
               {vec_opt("a", {0, -0.5, 0}, kAny, "first end point"),
                vec_opt("b", {0, 0.5, 0}, kAny, "second end point"),
                flt("radius", kNonNegative, "radius")}});
  v.push_back({KindId::CappedCylinder, "capped_cylinder", Category::Primitive,
               "a cylinder along the y axis with flat caps",
               "d = abs(vec2(length(p.xz), p.y)) - vec2(radius, half_height); min(max(d.x,d.y),0) + length(max(d,0))",
               Exactness::Exact, "",
               {flt("half_height", kNonNegative, "half the height"), flt("radius", kNonNegative, "radius")}});
  v.push_back({KindId::CappedCone, "capped_cone", Category::Primitive,
               "a cone frustum along the y axis, bottom radius at y = -half_height",
               "Quilez's exact capped cone in the (length(p.xz), p.y) half-plane", Exactness::Exact, "",
               {flt("half_height", kPositive, "half the height"),
                flt("bottom_radius", kNonNegative, "radius at y = -half_height"),
                flt("top_radius", kNonNegative, "radius at y = +half_height")}});
  v.push_back({KindId::Plane, "plane", Category::Primitive, "a half-space; solid below the plane",
               "dot(p, normalize(normal)) - offset", Exactness::Exact, "",
               {vec_opt("normal", {0, 1, 0}, kAny, "outward normal, any non-zero length"),
                flt_opt("offset", 0.0, kAny, "signed distance of the plane from the origin along the normal")}});
  v.push_back({KindId::Ellipsoid, "ellipsoid", Category::Primitive, "an axis-aligned ellipsoid",
               "(length(p/radii) - 1) * min(radii)",
               Exactness::Bound, "a bound with Lipschitz constant 1; exact for spheres (equal radii)",
               {vec("radii", kPositive, "semi-axes")}});
  v.push_back({KindId::Octahedron, "octahedron", Category::Primitive,
               "a regular octahedron with vertices at distance size on each axis",
               "Quilez's exact octahedron on abs(p)", Exactness::Exact, "",
               {flt("size", kNonNegative, "centre-to-vertex distance")}});
}

[[gnu::noinline]] void add_booleans_and_blends(std::vector<NodeKind>& v) {
  const std::string smooth_note =
      "a bound (never overestimates) inside the blend region of width k; exact outside it";
  // ---- booleans
  v.push_back({KindId::Union, "union", Category::Boolean, "everything inside any child",
               "min(d0, d1, ...)", Exactness::ExactIfChildrenExact,
               "exact outside the shape; inside, a bound where children overlap", {children(1)}});
  v.push_back({KindId::Intersection, "intersection", Category::Boolean, "what is inside every child",
               "max(d0, d1, ...)", Exactness::Bound, "a bound: exact only where one child is nearest",
               {children(1)}});
  v.push_back({KindId::Subtraction, "subtraction", Category::Boolean, "the first child minus all the others",
               "max(d0, -d1, -d2, ...)", Exactness::Bound, "a bound", {children(2)}});
  // ---- smooth blends: left folds over the children
  v.push_back({KindId::SmoothUnion, "smooth_union", Category::SmoothBlend, "union with a rounded seam",
               "quadratic: h = max(k-|a-b|,0)/k; min(a,b) - h*h*k/4; cubic: min(a,b) - h^3*k/6; "
               "exponential: m - k*log2(exp2((m-a)/k) + exp2((m-b)/k)), m = min(a,b)",
               Exactness::Bound, smooth_note, {children(1), blend_k(), kernel()}});
  v.push_back({KindId::SmoothIntersection, "smooth_intersection", Category::SmoothBlend,
               "intersection with a rounded seam", "-smin(-a, -b, k)", Exactness::Bound, smooth_note,
               {children(1), blend_k(), kernel()}});
  v.push_back({KindId::SmoothSubtraction, "smooth_subtraction", Category::SmoothBlend,
               "the first child minus the others, with a rounded seam", "-smin(-a, b, k)", Exactness::Bound,
               smooth_note, {children(2), blend_k(), kernel()}});
}

[[gnu::noinline]] void add_transforms_and_folds(std::vector<NodeKind>& v) {
  // ---- transforms
  v.push_back({KindId::Translate, "translate", Category::Transform, "moves the child by offset",
               "child(p - offset)", Exactness::ExactIfChildrenExact, "",
               {vec("offset", kAny, "displacement"), child()}});
  v.push_back({KindId::Rotate, "rotate", Category::Transform,
               "rotates the child: give axis and angle, or euler",
               "child(transpose(R) * p); euler applies x, then y, then z (R = Rz*Ry*Rx)",
               Exactness::ExactIfChildrenExact, "",
               {{"axis", FieldType::Vec3, false, {}, kAny, {}, {}, 0, "rotation axis, any non-zero length"},
                {"angle", FieldType::Float, false, {}, kAny, {}, {}, 0, "degrees, counter-clockwise about axis"},
                {"euler", FieldType::Vec3, false, {}, kAny, {}, {}, 0, "degrees about x, y and z"},
                child()}});
  v.back().forms = {{"axis", "angle"}, {"euler"}};
  v.push_back({KindId::Scale, "scale", Category::Transform, "uniform scale, distance corrected",
               "child(p / factor) * factor", Exactness::ExactIfChildrenExact, "",
               {flt("factor", kScaleFactor, "scale factor"), child()}});
  v.push_back({KindId::Round, "round", Category::DistanceOffset, "grows the child by radius, rounding edges",
               "child(p) - radius", Exactness::ExactIfChildrenExact, "exact outside when the child is exact",
               {flt("radius", kNonNegative, "offset"), child()}});
  v.push_back({KindId::Onion, "onion", Category::DistanceOffset, "a shell of the child's surface",
               "abs(child(p)) - thickness", Exactness::ExactIfChildrenExact, "",
               {flt("thickness", kNonNegative, "half the shell thickness"), child()}});
  // ---- folds
  v.push_back({KindId::Mirror, "mirror", Category::Fold,
               "mirror symmetry: the child's part on the positive side of each plane, reflected",
               "for each axis a in axes: p.a = abs(p.a - offset.a) + offset.a", Exactness::ExactIfChildrenExact,
               "exact when the child lies on the positive side of each plane; a bound otherwise",
               {{"axes", FieldType::Axes, true, {}, {}, {}, {}, 0, "which axes to mirror: a non-empty subset of \"xyz\""},
                vec_opt("offset", {0, 0, 0}, kAny, "a point on each mirror plane"), child()}});
  v.push_back({KindId::Repeat, "repeat", Category::Fold, "infinite repetition with a period per axis",
               "q.a = mod(p.a + period.a/2, period.a) - period.a/2 where period.a > 0; period 0 leaves the axis alone",
               Exactness::Bound, "exact while the child is symmetric and fits in its cell; a bound otherwise",
               {vec("period", kPeriod, "cell size per axis; 0 = not repeated"), child()}});
  v.push_back({KindId::RepeatFinite, "repeat_finite", Category::Fold,
               "count copies per axis, centred on the origin",
               "s = period; n = count; x = p + s*(n-1)/2; q = x - s*clamp(round(x/s), 0, n-1)", Exactness::Bound,
               "exact while the child is symmetric and fits in its cell; a bound otherwise",
               {vec("period", kPeriod, "spacing per axis; 0 = not repeated"),
                {"count", FieldType::CountVec3, false, {1, 1, 1}, Range{1.0, 100000.0}, {}, {}, 0, "copies per axis"},
                child()}});
  // ---- instances
  v.push_back({KindId::Instances, "instances", Category::Instances,
               "one child placed at every position of a vec3_array param, combined",
               "union: min over i of child(p - positions[i]); smooth_union: smin folded over i",
               Exactness::Bound, "as union or smooth_union",
               {{"positions", FieldType::ArrayParam, true, {}, {}, {}, {}, 0, "name of a vec3_array param"},
                {"combine", FieldType::Enum, false, {}, {}, {"union", "smooth_union"}, "union", 0, "how the copies combine"},
                blend_k(), kernel(), child()}});
}

[[gnu::noinline]] void add_iteration(std::vector<NodeKind>& v) {
  // ---- iteration, expanded at compile time
  v.push_back({KindId::Iterate, "iterate", Category::Iterate,
               "expands to combine(...combine(combine(base, body_0), body_1)..., body_{count-1}), "
               "body_i = body scaled by scale^i",
               "d = base; for i in 0..count-1: d = combine(d, scale(scale^i, body))", Exactness::Bound,
               "as its expansion",
               {{"count", FieldType::Count, true, {}, Range{0.0, double(kMaxIterateCount)}, {}, {}, 0, "number of iterations"},
                {"base", FieldType::Node, true, {}, {}, {}, {}, 0, "the starting shape"},
                {"body", FieldType::Node, true, {}, {}, {}, {}, 0, "the shape combined at each iteration"},
                {"combine", FieldType::Enum, false, {}, {},
                 {"union", "intersection", "subtraction", "smooth_union", "smooth_intersection", "smooth_subtraction"},
                 "subtraction", 0, "how each iteration's body combines with the result so far"},
                flt_opt("scale", 1.0, kScaleFactor, "uniform scale applied to the body per iteration; scale^(count-1) must stay within [1e-6, 1e6]"),
                blend_k(), kernel()}});
  // Each kind's bounds rule (catalogue/bounds_rules.cpp says why each holds).
  struct Rule {
    KindId id;
    BoundsRule rule;
    const char* doc;
  };
  const Rule rules[] = {
      {KindId::Sphere, bounds_rules::sphere, "[-r, r]^3 (r: the radius's maximum)"},
      {KindId::Box, bounds_rules::box, "[-half_size, half_size]"},
      {KindId::RoundBox, bounds_rules::box, "[-half_size, half_size]"},
      {KindId::Torus, bounds_rules::torus, "xz: major + minor; y: minor"},
      {KindId::Capsule, bounds_rules::capsule, "the hull of a and b, grown by the radius"},
      {KindId::CappedCylinder, bounds_rules::capped_cylinder, "xz: radius; y: half_height"},
      {KindId::CappedCone, bounds_rules::capped_cone, "xz: the larger radius; y: half_height"},
      {KindId::Plane, bounds_rules::plane, "one side of one axis for a constant axis normal; else unbounded"},
      {KindId::Ellipsoid, bounds_rules::ellipsoid, "[-radii, radii], growth min(radii) / max(radii)"},
      {KindId::Octahedron, bounds_rules::octahedron, "[-size, size]^3"},
      {KindId::Union, bounds_rules::union_, "the hull of the children's boxes"},
      {KindId::Intersection, bounds_rules::intersection, "the smallest child's box"},
      {KindId::Subtraction, bounds_rules::subtraction, "the first child's box"},
      {KindId::SmoothUnion, bounds_rules::smooth_union, "the hull grown by the fold's reach / growth"},
      {KindId::SmoothIntersection, bounds_rules::intersection, "the smallest child's box"},
      {KindId::SmoothSubtraction, bounds_rules::subtraction, "the first child's box"},
      {KindId::Translate, bounds_rules::translate, "the child's box moved by the offset's range"},
      {KindId::Rotate, bounds_rules::rotate, "the turned corners' box (a param angle: the cube around the farthest corner's ball)"},
      {KindId::Scale, bounds_rules::scale, "the child's box scaled by both ends of the factor's range"},
      {KindId::Round, bounds_rules::offset, "the child's box grown by radius / growth"},
      {KindId::Onion, bounds_rules::offset, "the child's box grown by thickness / growth"},
      {KindId::Mirror, bounds_rules::mirror, "the child's box clipped to the kept side and its mirror image"},
      {KindId::Repeat, bounds_rules::repeat, "unbounded on repeated axes, the child's box on the others"},
      {KindId::RepeatFinite, bounds_rules::repeat_finite, "the child's box widened by period * (count - 1) / 2"},
      {KindId::Instances, bounds_rules::instances, "the child's box moved over the positions' hull (smooth: grown by the reach)"},
  };
  for (const auto& r : rules) {
    v[static_cast<std::size_t>(r.id)].bounds = r.rule;
    v[static_cast<std::size_t>(r.id)].bounds_doc = r.doc;
  }
}

std::vector<NodeKind> build() {
  std::vector<NodeKind> v;
  add_primitives(v);
  add_booleans_and_blends(v);
  add_transforms_and_folds(v);
  add_iteration(v);
  return v;
}

}  // namespace

const std::vector<NodeKind>& catalogue() {
  static const std::vector<NodeKind> table = [] {
    auto t = build();
    // kind_info() indexes the table by KindId, so the table must list kinds in X-macro order.
    if (t.size() != kKindCount) throw InternalError("catalogue size does not match SDFC_NODE_KINDS");
    for (std::size_t i = 0; i < t.size(); ++i)
      if (static_cast<std::size_t>(t[i].id) != i) throw InternalError("catalogue out of order at " + t[i].op);
    return t;
  }();
  return table;
}

const NodeKind& kind_info(KindId id) { return catalogue()[static_cast<std::size_t>(id)]; }

const NodeKind* find_kind(const std::string& op) {
  static const std::map<std::string, const NodeKind*> by_name = [] {
    std::map<std::string, const NodeKind*> m;
    for (const auto& k : catalogue()) m[k.op] = &k;
    return m;
  }();
  auto it = by_name.find(op);
  return it == by_name.end() ? nullptr : it->second;
}

std::vector<std::string> kind_names() {
  std::vector<std::string> names;
  for (const auto& k : catalogue()) names.push_back(k.op);
  return names;
}

}  // namespace sdfc
