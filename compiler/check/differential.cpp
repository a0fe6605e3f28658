#include "check/differential.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "eval/eval.h"
#include "support/float_format.h"

namespace sdfc {

namespace {
std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
// Whether `matches` holds at one of p's 26 neighbours p + delta (s_x, s_y, s_z), s_i in {-1, 0, 1}
// (a point can sit on the cell borders of two or three axes at once, and rounding can move it
// across all of them: found by the eval fuzzer, a repeat's border in z, a random x on its border
// too, both cells changed), for delta = 4 ulp of the largest magnitude on the walked paths, and
// then of the point's own magnitude: the walk counts a magnitude below a stretch in whichever axis
// is largest, so a factor of 1e-6 on z makes the first delta a million times the point's z error,
// past the jump it is meant to straddle (random graphs: a stretch under a repeat).
template <typename Match>
bool matches_at_a_neighbour(const TolerancePolicy& policy, const glm::dvec3& p, Match matches) {
  const double ulp4 = 4.0 * std::ldexp(1.0, -23);
  const double own = ulp4 * (1.0 + std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}));
  const double walked = ulp4 * policy.magnitude(p);
  for (double delta : {walked, own}) {
    for (int n = 0; n < 27; ++n) {
      if (n == 13) continue;  // (0, 0, 0): the point itself
      cpu::V3<double> q(p.x, p.y, p.z);
      for (int axis = 0, code = n; axis < 3; ++axis, code /= 3) q[axis] += (code % 3 - 1) * delta;
      if (matches(q)) return true;
    }
    if (own >= walked) break;
  }
  return false;
}

std::string percent(std::size_t part, std::size_t whole) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", whole ? 100.0 * double(part) / double(whole) : 0.0);
  return buf;
}
}  // namespace

std::string DifferentialReport::summary() const {
  std::string s = tested_name + " vs double reference: " + std::to_string(points) + " points, " +
                  std::to_string(outside) + " outside the budget";
  if (non_finite) s += " (" + std::to_string(non_finite) + " NaN or Inf)";
  if (rescued_by_neighbour) s += ", " + std::to_string(rescued_by_neighbour) + " within it only at a neighbour (field jumps)";
  if (unresolvable)
    s += ", " + std::to_string(unresolvable) +
         " not compared (float cannot place the point in a repetition's cell there: the period is below twice its error, or "
         "branches that see it mirrored or turned meet cell borders: spec/tolerance.md)";
  s += "\n  compared " + std::to_string(compared()) + " of " + std::to_string(points) + " points (" + percent(compared(), points) +
       ")";
  if (!enough_compared())
    s += ": FEWER THAN " + fmt(100 * kMinComparedShare) + "%, so the check has not held this evaluation to the reference";
  if (compared())
    s += "\n  worst: error " + fmt(worst.error) + " at (" + fmt(worst.point.x) + ", " + fmt(worst.point.y) + ", " +
         fmt(worst.point.z) + "), reference " + fmt(worst.reference) + ", tested " + fmt(worst.tested) + ", budget " +
         fmt(worst.budget) + " (" + fmt(worst.budget > 0 ? 100.0 * worst.error / worst.budget : 0.0) + "% of budget)";
  else
    s += "\n  worst: none (no point was compared)";
  s += "\n  policy: budget(p) = 32 ulp(1 + |reference|) + along the worst path of the evaluated IR (longest " +
       std::to_string(policy.path_length) + " nodes) 8 ulp of each node's magnitude 1 + |its point| + its values, times its Lipschitz bound where above 1";
  if (policy.uniform_rotations) s += " + " + std::to_string(policy.uniform_rotations) + " rotations * 2^-11 * (1 + |point|)";
  s += " (scene scale S " + fmt(policy.scene_scale) + ")";
  return s;
}

DifferentialReport compare_to_reference(const Module& m, const std::vector<glm::dvec3>& points,
                                        const std::vector<double>& tested, const std::string& tested_name) {
  return compare_to_reference(m, m, points, tested, tested_name);
}

DifferentialReport compare_to_reference(const Module& m, const Module& tested_module, const std::vector<glm::dvec3>& points,
                                        const std::vector<double>& tested, const std::string& tested_name) {
  DifferentialReport r;
  r.tested_name = tested_name;
  r.policy = tolerance_policy(tested_module);
  r.points = points.size();
  Evaluator<double> ref(m);
  std::vector<cpu::V3<double>> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.push_back({p.x, p.y, p.z});
  std::vector<double> expected(points.size());
  ref.distances_parallel(pts.data(), pts.size(), expected.data());
  std::vector<char> unresolved;
  const std::vector<double> budgets = r.policy.budgets(points, expected, 0, &unresolved);
  double worst_ratio = -1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    PointResult pr{points[i], expected[i], tested[i], std::fabs(tested[i] - expected[i]), budgets[i]};
    bool finite = std::isfinite(pr.reference) && std::isfinite(pr.tested);
    if (finite && unresolved[i]) {
      ++r.unresolvable;  // no float answer is wrong here (TolerancePolicy::resolvable); NaN still is
      continue;
    }
    bool pass = finite && pr.error <= pr.budget;
    if (finite && !pass) {
      pass = matches_at_a_neighbour(r.policy, points[i], [&](const cpu::V3<double>& q) {
        double at_neighbour = std::fabs(ref.distance(q) - pr.tested);
        if (at_neighbour > pr.budget) return false;
        pr.error = at_neighbour;  // the error that counts: against the answer float rounding allows
        return true;
      });
      if (pass) ++r.rescued_by_neighbour;
    }
    if (!finite) {
      ++r.non_finite;
      pr.error = INFINITY;
    }
    if (!pass) ++r.outside;
    // The worst point is the largest error relative to its budget (failures have ratios above 1).
    double ratio = pr.budget > 0 ? pr.error / pr.budget : (pr.error > 0 ? INFINITY : 0.0);
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      r.worst = pr;
    }
  }
  return r;
}

std::string ColourReport::summary() const {
  std::string s = tested_name + " colours vs double reference: " + std::to_string(points) + " points, " + std::to_string(outside) +
                  " outside the tolerance, " + std::to_string(undecided) +
                  " undecided (surfaces of other colours within twice the distance budget: not compared)";
  s += "\n  compared " + std::to_string(compared()) + " of " + std::to_string(points) + " points (" + percent(compared(), points) +
       ", " + percent(undecided, points) + " undecided)";
  if (!enough_compared())
    s += ": FEWER THAN " + fmt(100 * kMinComparedShare) + "%, so the check has not held these colours to the reference";
  auto v = [](const glm::dvec3& c) { return "(" + fmt(c.x) + ", " + fmt(c.y) + ", " + fmt(c.z) + ")"; };
  if (points > undecided)
    s += "\n  worst: error " + fmt(worst_error) + " at " + v(worst_point) + ", reference " + v(worst_reference) + ", tested " +
         v(worst_tested) + ", allowed " + fmt(worst_allowed);
  return s;
}

ColourReport compare_colours(const Module& m, const std::vector<glm::dvec3>& points, const std::vector<glm::dvec3>& tested,
                             const std::string& tested_name) {
  ColourReport r;
  r.tested_name = tested_name;
  r.points = points.size();
  if (tested.size() != points.size()) throw InternalError("compare_colours: " + std::to_string(tested.size()) + " colours for " +
                                                          std::to_string(points.size()) + " points");
  // Without culling, as the colour function is written.
  Evaluator<Coloured<double>> reference(m, {}, false);
  const std::vector<ColourSample> ref = colours_at(reference, points);
  std::vector<double> distances(ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) distances[i] = ref[i].distance;
  const TolerancePolicy policy = tolerance_policy(m);
  std::vector<char> unresolved;
  const std::vector<double> budgets = policy.budgets(points, distances, 0, &unresolved);
  auto error_of = [](const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 d = glm::abs(a - b);
    double e = std::max(d.x, std::max(d.y, d.z));
    return std::isfinite(e) ? e : INFINITY;
  };
  double worst_ratio = -1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // Undecided: a surface of another colour within what float may move the distances by, or a
    // point float cannot place in a repetition's cell (as the distance check, not compared).
    if (!(ref[i].margin > 2 * budgets[i]) || unresolved[i]) {
      ++r.undecided;
      continue;
    }
    double error = error_of(tested[i], ref[i].colour);
    const double allowed = kColourTolerance + ref[i].slack;
    // At a repetition's cell border the colour may jump as the distance does: either side's colour
    // is a float answer (the neighbours of the distance check).
    bool pass = error <= allowed;
    if (!pass)
      pass = matches_at_a_neighbour(policy, points[i], [&](const cpu::V3<double>& q) {
        const ColourSample c = colours_at(reference, {glm::dvec3(q.x, q.y, q.z)}, 1)[0];
        return error_of(tested[i], c.colour) <= kColourTolerance + c.slack;
      });
    if (!pass) ++r.outside;
    if (pass) error = std::min(error, allowed);  // the error that counts: within a neighbour's
    if (error / allowed > worst_ratio) {
      worst_ratio = error / allowed;
      r.worst_point = points[i];
      r.worst_reference = ref[i].colour;
      r.worst_tested = tested[i];
      r.worst_error = error;
      r.worst_allowed = allowed;
    }
  }
  return r;
}

std::vector<glm::dvec3> float_colours(const Module& m, const std::vector<glm::dvec3>& points) {
  Evaluator<Coloured<float>> e(m, {}, false);
  std::vector<glm::dvec3> out;
  out.reserve(points.size());
  for (const ColourSample& c : colours_at(e, points)) out.push_back(c.colour);
  return out;
}

}  // namespace sdfc
