#pragma once
// Shared helpers for the test suites: compile scenes from strings, run the CLI, sample points.
#include <random>
#include <string>
#include <vector>

#include "driver.h"
#include "eval/eval.h"

namespace sdfc::test {

std::string source_dir();
// examples/NAME in the source tree.
std::string example_file(const std::string& name);
// A file NAME in this process's folder under the system's temporary folder (tests write nowhere
// else), with `content` written to it when given; its path.
std::string scratch_file(const std::string& name, const std::string& content = "");
std::string read_text(const std::string& path);
std::vector<std::string> example_paths();

// Validates a scene given as JSON text; REQUIREs success and returns it.
Scene scene_from(const std::string& json_text);
// The diagnostics a bad scene produces (REQUIREs that it is rejected).
std::vector<Diagnostic> errors_of(const std::string& json_text);
// Whether any diagnostic has this pointer and contains `text`.
bool has_error(const std::vector<Diagnostic>& diags, const std::string& pointer, const std::string& text);

// Runs build/sdfc with arguments; returns the exit code, stdout and stderr.
struct RunResult {
  int exit_code;
  std::string out, err;
};
RunResult run_sdfc(const std::string& args, const std::string& stdin_file = "");
RunResult run_sdfc(const std::string& args, const std::string& stdin_file, const std::string& wrapper);
// The same inside `xvfb-run -a` (a virtual X display), with a 120 s timeout.
RunResult run_sdfc_under_xvfb(const std::string& args);

// Points that probe a scene: the origin, axis planes, a grid and random points in [-r, r]^3.
std::vector<glm::dvec3> probe_points(std::uint32_t seed, std::size_t random_count, double r);
// Random points only: away from cell borders and symmetry planes, where a repeated field can jump.
std::vector<glm::dvec3> random_points(std::uint32_t seed, std::size_t count, double r);

// Largest difference between two modules' fields over the points, in the same precision.
template <typename T>
double max_field_difference(const Module& a, const Module& b, const std::vector<glm::dvec3>& points) {
  Evaluator<T> ea(a), eb(b);
  double worst = 0;
  for (const auto& p : points) {
    typename Evaluator<T>::vec3 q(static_cast<T>(p.x), static_cast<T>(p.y), static_cast<T>(p.z));
    double da = static_cast<double>(ea.distance(q)), db = static_cast<double>(eb.distance(q));
    double diff = std::fabs(da - db) / std::max(1.0, std::fabs(da));
    if (!(diff <= worst)) worst = diff;  // NaN counts as the worst
  }
  return worst;
}

// A compass search for a local maximum of f from p: tries a step along each axis and each of the
// cube's diagonals, both ways (14 directions), moves to the best that improves (and doubles the
// step), or halves the step; stops below min_step or after max_evals evaluations. f is -inf where
// the search may not go. The bounds and Lipschitz sampling tests climb from their worst points with
// it rather than trusting their random draws.
template <typename F>
glm::dvec3 ascend(const F& f, glm::dvec3 p, double step, double min_step, int max_evals) {
  static const std::vector<glm::dvec3> directions = [] {
    std::vector<glm::dvec3> d;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (int nonzero = (x != 0) + (y != 0) + (z != 0); nonzero == 1 || nonzero == 3)
            d.push_back(glm::normalize(glm::dvec3(x, y, z)));
    return d;
  }();
  double fp = f(p);
  for (int evals = 0; step >= min_step && evals < max_evals;) {
    glm::dvec3 best = p;
    double best_f = fp;
    for (const auto& d : directions) {
      glm::dvec3 q = p + step * d;
      double v = f(q);
      ++evals;
      if (v > best_f) best = q, best_f = v;
    }
    if (best_f > fp) {
      p = best, fp = best_f, step *= 2;
    } else {
      step *= 0.5;
    }
  }
  return p;
}

}  // namespace sdfc::test
