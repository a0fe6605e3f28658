#pragma once
// Holds a float evaluation of a scene (the shader, or the float interpreter) against the double
// reference, point by point, under the tolerance policy (spec/tolerance.md).
#include <string>
#include <vector>

#include "check/tolerance.h"
#include "ir/ir.h"

namespace sdfc {

// A check that compared few of its points has shown little: a report passes only when at least this
// share of its points was compared (not "not compared" / "undecided"). The point set
// (check/sample_points.h) puts about a tenth of its points on fold planes and cell borders on purpose,
// where float may rightly be unable to decide, and the rest where it can; a scene that leaves more
// than half undecided has a field that float cannot resolve almost anywhere, and a pass would say
// nothing about it (issue 26: a twist of radius 0 over a repeat_finite, 2000 of 2000 not compared,
// "check passed"). Every example compares all of its distance points and most of its colours.
inline constexpr double kMinComparedShare = 0.5;

struct PointResult {
  glm::dvec3 point{0.0};
  double reference = 0, tested = 0, error = 0, budget = 0;
};

struct DifferentialReport {
  std::string tested_name;  // "shader (llvmpipe ...)", "float interpreter"
  TolerancePolicy policy;
  std::size_t points = 0;
  std::size_t outside = 0;          // points outside the budget (non-finite ones included)
  std::size_t non_finite = 0;       // NaN or Inf on either side
  std::size_t rescued_by_neighbour = 0;  // within budget only at a neighbour (the field jumps there)
  std::size_t unresolvable = 0;     // finite, but beyond float's resolution of a repetition cell (not compared)
  PointResult worst;                // the point with the largest error / budget (meaningless when none was compared)
  std::size_t compared() const { return points - unresolvable; }
  // At least kMinComparedShare of the points compared (and at least one point).
  bool enough_compared() const { return points > 0 && double(compared()) >= kMinComparedShare * double(points); }
  bool ok() const { return outside == 0 && enough_compared(); }
  std::string summary() const;
};

// The colours of a scene with colour (spec/tolerance.md, "Colour"): at each point the tested colour
// is within kColourTolerance + the reference's slack of the double reference's colour (largest
// component difference), unless the reference's margin is at most twice the point's distance
// budget: then a float evaluation may rightly decide for another surface, and the point is counted
// as undecided, not compared.
inline constexpr double kColourTolerance = 1e-4;
struct ColourReport {
  std::string tested_name;
  std::size_t points = 0, outside = 0, undecided = 0;
  glm::dvec3 worst_point{0.0}, worst_reference{0.0}, worst_tested{0.0};
  double worst_error = 0, worst_allowed = 0;
  std::size_t compared() const { return points - undecided; }
  // As DifferentialReport: a report of no points (a scene without colour) has nothing to hold, and
  // is not a failure; a report of points must have compared at least kMinComparedShare of them.
  bool enough_compared() const { return points == 0 || double(compared()) >= kMinComparedShare * double(points); }
  bool ok() const { return outside == 0 && enough_compared(); }
  std::string summary() const;
};
ColourReport compare_colours(const Module& m, const std::vector<glm::dvec3>& points, const std::vector<glm::dvec3>& tested,
                             const std::string& tested_name);
// Evaluator<Coloured<float>>'s colours at the points: the float interpreter's side of the check.
std::vector<glm::dvec3> float_colours(const Module& m, const std::vector<glm::dvec3>& points);

// `reference_module` is evaluated in double at each point; `tested[i]` is the float value at points[i],
// computed from `tested_module` (the IR the tested evaluator runs: its budget follows that IR's paths,
// tolerance.h). A point passes when |tested - reference| <= budget(p), or, where the field is
// discontinuous (a repetition cell border), when tested is within budget of the reference at one of
// the 26 neighbours p + delta s, s in {-1, 0, 1}^3 (a point can be on the borders of several axes),
// delta = 4 * 2^-23 * M(p), M(p) the largest magnitude on the walked paths: float rounding inside
// the shader moves a point by that much, so either side of a jump is a correct float answer. Points
// that float cannot place in a repetition's cell (TolerancePolicy::resolvable) are counted apart and
// not compared, unless a side is NaN or infinite.
DifferentialReport compare_to_reference(const Module& reference_module, const Module& tested_module,
                                        const std::vector<glm::dvec3>& points, const std::vector<double>& tested,
                                        const std::string& tested_name);
// The same for an evaluation of the reference module itself (the shader and the float interpreter).
DifferentialReport compare_to_reference(const Module& reference_module, const std::vector<glm::dvec3>& points,
                                        const std::vector<double>& tested, const std::string& tested_name);

}  // namespace sdfc
