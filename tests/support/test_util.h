#pragma once
// Shared helpers for the test suites: compile scenes from strings, run the CLI, sample points.
#include <random>
#include <string>
#include <vector>

#include "driver.h"
#include "eval/eval.h"

namespace sdfc::test {

std::string source_dir();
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

}  // namespace sdfc::test
