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
    case Category::Colour: return "colour";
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
    case Exactness::Scaled: return "scaled";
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

std::string NodeKind::limit_text(const FieldLimit& l) const {
  std::string lhs = l.magnitude ? "|" + l.field + "|" : l.field;
  const FieldSpec* only = l.limits.size() == 1 ? field(l.limits[0]) : nullptr;
  if (only && only->type == FieldType::Float) return lhs + " <= " + l.limits[0];
  std::string all;
  for (const auto& name : l.limits) all += (all.empty() ? "" : ", ") + name;
  return lhs + " <= min(" + all + ")";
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
// A pyramid's base: its height / base ratio is squared in the formula, so both stay within [1e-6, 1e6].
const Range kSizeRatio{1e-6, 1e6};
// A triangle's corners, within 1000: a sliver with its short edge 1e6 away (two corners 3 apart near
// -1e6, one at the origin) is another shape in float (78 units off near the origin; the eval fuzzer).
const Range kCorner{-1e3, 1e3};
const Range kColour{0.0, 1.0};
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
// An angle in degrees within [0.001, 179]: (sin, cos) are computed once (Lowered::SinCosDegrees).
// Not 0 (a cone or arc of nothing), nor so small that its sine is below the smallest normal float
// (1.2e-38 degrees: GLSL may flush the sine to 0 and draw another shape; random graphs found it),
// and not 180: float's sin(radians(180)) is -8.7e-8, which turns the arc's and the cone's side tests
// over on their axis.
FieldSpec aperture(std::string name, std::string doc) {
  return {std::move(name), FieldType::Float, true, {}, Range{0.001, 179.0}, {}, {}, 0, std::move(doc), Lowered::SinCosDegrees};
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
  v.back().limits = {{"radius", {"half_size"}}};
  v.push_back({KindId::Torus, "torus", Category::Primitive, "a ring around the y axis",
               "length(vec2(length(p.xz) - major_radius, p.y)) - minor_radius", Exactness::Exact,
               "inside, a bound where minor_radius > major_radius (the tube crosses the axis)",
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
               {{"normal", FieldType::Vec3, false, {0, 1, 0}, kAny, {}, {}, 0, "outward normal, any non-zero length", Lowered::Normalized},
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

// The primitives added after the first ten (their ids follow iterate's: ids are stable). Exact
// distances are Quilez's ("Distance functions", iquilezles.org) in sdfc's spelling: y is each
// shape's axis, lengths go through sdf_length (no overflow), and every formula is finite at zero
// sizes. Their helpers: glsl/kinds_glsl.cpp and eval/kinds_cpu.h.
[[gnu::noinline]] void add_more_primitives(std::vector<NodeKind>& v) {
  v.push_back({KindId::BoxFrame, "box_frame", Category::Primitive, "the edges of a box, as square bars",
               "q = abs(p) - half_size; w = abs(q + thickness) - thickness; the nearest of the three bar families",
               Exactness::Exact, "",
               {vec("half_size", kNonNegative, "half the edge lengths, bars included"),
                flt("thickness", kNonNegative, "the bars' width, inward from the faces; at most the smallest half size")}});
  v.back().limits = {{"thickness", {"half_size"}}};
  v.push_back({KindId::HexPrism, "hex_prism", Category::Primitive, "a hexagonal prism along the y axis",
               "abs(p).xz folded across the hexagon's 60-degree mirror, then a capped 2D distance", Exactness::Exact, "",
               {flt("radius", kNonNegative, "distance from the axis to each flat side (the apothem)"),
                flt("half_height", kNonNegative, "half the length along y")}});
  v.push_back({KindId::OctagonPrism, "octagon_prism", Category::Primitive, "an octagonal prism along the y axis",
               "abs(p).xz folded across the octagon's two mirrors, then a capped 2D distance", Exactness::Exact, "",
               {flt("radius", kNonNegative, "distance from the axis to each flat side (the apothem)"),
                flt("half_height", kNonNegative, "half the length along y")}});
  v.push_back({KindId::TriPrism, "tri_prism", Category::Primitive,
               "a prism along the y axis on an equilateral triangle with a vertex towards +z",
               "max(abs(p.y) - half_height, max(abs(p.x) * 0.8660254 + p.z / 2, -p.z) - radius / 2)", Exactness::Bound,
               "a bound (the largest of its planes' distances): exact inside and facing a side, less near its edges",
               {flt("radius", kNonNegative, "distance from the axis to each vertex (the circumradius)"),
                flt("half_height", kNonNegative, "half the length along y")}});
  v.push_back({KindId::Link, "link", Category::Primitive, "a chain link in the xy plane, elongated along y",
               "q = (p.x, max(abs(p.y) - half_length, 0), p.z); length(vec2(length(q.xy) - major_radius, q.z)) - minor_radius",
               Exactness::Exact,
               "inside, a bound where minor_radius > major_radius (the tube crosses the axis)",
               {flt("half_length", kNonNegative, "half the length of the straight sides"),
                flt("major_radius", kNonNegative, "radius of the centre line's half circles"),
                flt("minor_radius", kNonNegative, "radius of the wire")}});
  v.push_back({KindId::RoundCone, "round_cone", Category::Primitive,
               "the hull of two balls on the y axis: bottom_radius at y = -half_height, top_radius at +half_height",
               "the nearest of the two balls and the cone tangent to both (one ball holding the other: the larger ball)",
               Exactness::Exact, "",
               {flt("bottom_radius", kNonNegative, "radius of the ball at y = -half_height"),
                flt("top_radius", kNonNegative, "radius of the ball at y = +half_height"),
                flt("half_height", kNonNegative, "half the distance between the balls' centres")}});
  v.push_back({KindId::CappedTorus, "capped_torus", Category::Primitive,
               "an arc of a ring around the y axis, centred on +z, spanning angle degrees to either side",
               "within the arc: length(vec2(length(p.xz) - major_radius, p.y)) - minor_radius; past it: the distance "
               "to the arc's end minus minor_radius",
               Exactness::Exact,
               "inside, a bound where minor_radius > major_radius (the tube crosses the axis)",
               {flt("major_radius", kNonNegative, "radius of the centre circle"),
                flt("minor_radius", kNonNegative, "radius of the tube"),
                aperture("angle", "half the arc, in degrees from +z (179: nearly the whole ring)")}});
  v.push_back({KindId::CutSphere, "cut_sphere", Category::Primitive, "a ball cut flat: the part below y = cut_height",
               "the nearest of the spherical part, the flat disc and their rim, in the (length(p.xz), p.y) half-plane",
               Exactness::Exact, "",
               {flt("radius", kNonNegative, "radius of the ball"),
                flt("cut_height", kAny, "height of the cut; -radius leaves nothing, radius the whole ball")}});
  v.back().limits = {{"cut_height", {"radius"}, true}};
  v.push_back({KindId::CutHollowSphere, "cut_hollow_sphere", Category::Primitive,
               "a bowl: the part of a spherical shell below y = cut_height",
               "(above the rim's cone: the distance to the rim; else abs(length(p) - radius)) - thickness",
               Exactness::Bound, "exact outside; inside, a bound (exact while the thickness is small against radius and rim)",
               {flt("radius", kNonNegative, "radius of the shell's middle surface"),
                flt("cut_height", kAny, "height of the rim"),
                flt("thickness", kNonNegative, "half the shell's thickness")}});
  v.back().limits = {{"cut_height", {"radius"}, true}};
  v.push_back({KindId::Pyramid, "pyramid", Category::Primitive,
               "a square pyramid: base at y = -height / 2, apex at y = +height / 2",
               "Quilez's pyramid on a unit base (its four faces), scaled by 2 half_base, and the base", Exactness::Exact, "",
               {flt("half_base", kSizeRatio, "half the base's edge length"),
                flt("height", Range{0.0, 1e6}, "base to apex")}});
  v.push_back({KindId::Rhombus, "rhombus", Category::Primitive,
               "a rhombus slab: diagonals along x and z, extruded along y, its edges rounded",
               "the 2D rhombus distance minus radius, capped at abs(p.y) = half_height", Exactness::Exact, "",
               {flt("half_width", kNonNegative, "half the diagonal along x"),
                flt("half_depth", kNonNegative, "half the diagonal along z"),
                flt("half_height", kNonNegative, "half the thickness along y"),
                flt("radius", kNonNegative, "rounding of the rhombus's corners, added outside it")}});
  v.push_back({KindId::RoundedCylinder, "rounded_cylinder", Category::Primitive,
               "a cylinder along the y axis with rounded rims",
               "d = vec2(length(p.xz) - radius + rounding, abs(p.y) - half_height + rounding); "
               "min(max(d.x,d.y),0) + length(max(d,0)) - rounding",
               Exactness::Exact, "",
               {flt("half_height", kNonNegative, "half the height, rounding included"),
                flt("radius", kNonNegative, "radius, rounding included"),
                flt("rounding", kNonNegative, "radius of the rims, at most the radius and the half height")}});
  v.back().limits = {{"rounding", {"radius", "half_height"}}};
  v.push_back({KindId::SolidAngle, "solid_angle", Category::Primitive,
               "a ball's cone-shaped sector: apex at the origin, axis +y, angle degrees from the axis",
               "max(length(p) - radius, the signed distance to the cone's side segment)", Exactness::Exact, "",
               {flt("radius", kNonNegative, "radius of the ball"),
                aperture("angle", "the cone's half angle in degrees (over 90: more than a hemisphere)")}});
  v.push_back({KindId::InfiniteCylinder, "infinite_cylinder", Category::Primitive, "an endless cylinder along the y axis",
               "length(p.xz) - radius", Exactness::Exact, "", {flt("radius", kNonNegative, "radius")}});
  v.push_back({KindId::Triangle, "triangle", Category::Primitive, "a triangle with corners a, b and c, thickened",
               "the distance to the triangle (its plane over the inside, its nearest edge elsewhere) - thickness",
               Exactness::Exact, "thickness 0: exact and unsigned (never negative)",
               {vec_opt("a", {-0.5, -0.5, 0}, kCorner, "first corner"), vec_opt("b", {0.5, -0.5, 0}, kCorner, "second corner"),
                vec_opt("c", {0, 0.5, 0}, kCorner, "third corner"),
                flt_opt("thickness", 0.0, kNonNegative, "half the slab's thickness (its edges are rounded)")}});
}

namespace lipschitz_rules {
// stretch: s * child(p / s) with s the largest factor: the gradient is max(s) * grad(child)(p / s) / s,
// at most max(s) / min(s) times the child's bound.
double stretch(const BoundsInput& in, double children) {
  double lo = INFINITY, hi = 0;
  for (const Interval& c : in.args[0]) lo = std::min(lo, c.lo), hi = std::max(hi, c.hi);
  return lo > 0 ? children * hi / lo : INFINITY;
}
// displace: child + a sin(f x) sin(f y) sin(f z); the offset's gradient is a f times a vector of
// norm at most 1 (its squared norm is c1^2 s2^2 s3^2 + s1^2 (c2^2 s3^2 + s2^2 c3^2) <= c1^2 + s1^2).
double displace(const BoundsInput& in, double children) {
  return children + in.args[0][0].abs_max() * in.args[1][0].abs_max();
}
// twist and bend: child(T(c(p))) + max(r - radius, 0), c pulling the plane onto the disc (1-Lipschitz,
// a projection onto a convex set), T turning it by k t (k = rate in radians per unit). T's Jacobian is
// a rotation times I + k w e_t^T with |w| the plane's radius, at most `radius` after c: its norm is at
// most 1 + k radius. The excess adds at most 1.
double turn(const BoundsInput& in, double children) {
  const double k = in.args[0][0].abs_max() * 0.017453292519943295, r = in.args[1][0].abs_max();
  return children * (1.0 + k * r) + 1.0;
}
}  // namespace lipschitz_rules

// Deformations whose Lipschitz factor exceeds 1 (the full shader steps d / L).
[[gnu::noinline]] void add_deformations(std::vector<NodeKind>& v) {
  v.push_back({KindId::Stretch, "stretch", Category::Transform, "scales the child by a factor per axis",
               "child(p / factor) * max(factor)", Exactness::Scaled,
               "exact along the largest factor's axis for an exact child; elsewhere up to max / min times the distance",
               {vec("factor", kScaleFactor, "scale factor per axis"), child()}});
  v.back().lipschitz_rule = lipschitz_rules::stretch;
  v.back().lipschitz_doc = "max(factor) / min(factor) × children's";
  v.push_back({KindId::Displace, "displace", Category::DistanceOffset,
               "ripples the child's surface by a product of sines",
               "child(p) + amplitude * sin(frequency * p.x) * sin(frequency * p.y) * sin(frequency * p.z)",
               Exactness::Scaled, "the child's distance moved by at most |amplitude|",
               {flt("amplitude", Range{-1e3, 1e3}, "height of the ripples, in scene units"),
                flt("frequency", Range{0.0, 1e3}, "ripples per 2 pi units along each axis"), child()}});
  v.back().lipschitz_rule = lipschitz_rules::displace;
  v.back().lipschitz_doc = "children's + |amplitude| × frequency";
}

[[gnu::noinline]] void add_colour(std::vector<NodeKind>& v) {
  // The distance is the child's; the colour is the node's own (spec/nodes.md, "Colour"). Any node's
  // "color" member is this node around it.
  v.push_back({KindId::Color, "color", Category::Colour, "paints the child one colour",
               "child(p); colour: the given colour, over any colour inside the child", Exactness::ExactIfChildrenExact, "",
               {vec("color", kColour, "linear RGB albedo, each component in [0, 1]"), child()}});
}

// The turning deformations, appended after colour (kind ids are stable: append only).
[[gnu::noinline]] void add_turns(std::vector<NodeKind>& v) {
  // The turn's gradient grows with the distance from its axis, so the point is first pulled in to
  // `radius`, which bounds it (lipschitz_rules::turn).
  const std::string turn_note = "the child's distance, scaled by up to its factor, within radius of the axis; past it, the value there plus the way out";
  const Range turn_rate{-3600.0, 3600.0};
  v.push_back({KindId::Twist, "twist", Category::Transform,
               "twists the child about the y axis: its slice at height y turned by rate * y degrees",
               "q = p with p.xz pulled onto the disc of radius; a = rate * q.y degrees; "
               "child(rotate q.xz by -a) + max(length(p.xz) - radius, 0)",
               Exactness::Scaled, turn_note,
               {flt("rate", turn_rate, "degrees of turn per unit of y (x towards z)"),
                flt("radius", kNonNegative, "how far from the y axis the twist reaches: make it the child's extent"), child()}});
  v.back().lipschitz_rule = lipschitz_rules::turn;
  v.back().lipschitz_doc = "children's × (1 + k × radius) + 1, k = |rate| in radians per unit";
  v.push_back({KindId::Bend, "bend", Category::Transform,
               "bends the child about the z axis: its slice at x turned by rate * x degrees",
               "q = p with p.xy pulled onto the disc of radius; a = rate * q.x degrees; "
               "child(rotate q.xy by -a) + max(length(p.xy) - radius, 0)",
               Exactness::Scaled, turn_note,
               {flt("rate", turn_rate, "degrees of turn per unit of x (x towards y)"),
                flt("radius", kNonNegative, "how far from the z axis the bend reaches: make it the child's extent"), child()}});
  v.back().lipschitz_rule = lipschitz_rules::turn;
  v.back().lipschitz_doc = "children's × (1 + k × radius) + 1, k = |rate| in radians per unit";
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
                blend_k(), kernel(), child(),
                {"colors", FieldType::ArrayParam, false, {}, kColour, {}, {}, 0,
                 "name of a vec3_array param of colours (each component in [0, 1]): copy i takes colour i mod their count"}}});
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
}

// Each kind's bounds rule (catalogue/bounds_rules.cpp says why each holds), once every kind is in.
[[gnu::noinline]] void attach_bounds_rules(std::vector<NodeKind>& v) {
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
      {KindId::BoxFrame, bounds_rules::box, "[-half_size, half_size]"},
      {KindId::HexPrism, bounds_rules::hex_prism, "xz: radius / cos(30 degrees); y: half_height"},
      {KindId::OctagonPrism, bounds_rules::octagon_prism, "xz: radius / cos(22.5 degrees); y: half_height"},
      {KindId::TriPrism, bounds_rules::tri_prism, "xz: radius; y: half_height; growth 0.44 (the bound's slowest rise, at a corner)"},
      {KindId::Link, bounds_rules::link, "x: major + minor; y: half_length + major + minor; z: minor"},
      {KindId::RoundCone, bounds_rules::round_cone, "xz: the larger radius; y: the two balls' hull"},
      {KindId::CappedTorus, bounds_rules::torus, "the whole ring's: xz: major + minor; y: minor"},
      {KindId::CutSphere, bounds_rules::sphere, "the ball's: [-radius, radius]^3"},
      {KindId::CutHollowSphere, bounds_rules::cut_hollow_sphere, "[-(radius + thickness), radius + thickness]^3"},
      {KindId::Pyramid, bounds_rules::pyramid, "xz: half_base; y: height / 2"},
      {KindId::Rhombus, bounds_rules::rhombus, "x: half_width + radius; y: half_height; z: half_depth + radius"},
      {KindId::RoundedCylinder, bounds_rules::capped_cylinder, "xz: radius; y: half_height"},
      {KindId::SolidAngle, bounds_rules::sphere, "the ball's: [-radius, radius]^3"},
      {KindId::InfiniteCylinder, bounds_rules::infinite_cylinder, "xz: radius; unbounded along y"},
      {KindId::Triangle, bounds_rules::triangle, "the corners' hull grown by the thickness"},
      {KindId::Stretch, bounds_rules::stretch, "the child's box scaled per axis by both ends of each factor's range"},
      {KindId::Displace, bounds_rules::displace, "the child's box grown by |amplitude| / growth"},
      {KindId::Color, bounds_rules::child, "the child's box"},
      {KindId::Twist, bounds_rules::twist, "xz: the child's xz radius when within radius, else unbounded; y: the child's"},
      {KindId::Bend, bounds_rules::bend, "xy: the child's xy radius when within radius, else unbounded; z: the child's"},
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
  add_more_primitives(v);
  add_deformations(v);
  add_colour(v);
  add_turns(v);
  attach_bounds_rules(v);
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
