// The field specs and ranges the kind files share, with why each range is what it is.
#include "kinds/kind_api.h"

namespace sdfc::fields {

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

}  // namespace sdfc::fields
