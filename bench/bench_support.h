#pragma once
// What every benchmark section shares: repeated timing with medians and spread, CSV output,
// progress lines, and where the run writes its files. One place, so every table and plot is
// measured and written the same way.
#include <chrono>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace sdfc::bench {

struct BenchOptions {
  bool quick = false;               // about 20 seconds on 2 cores: fewer sizes, counts and repeats
  std::string out_dir = "bench-out";
  std::vector<std::string> sections;  // empty: all of kSections
  bool plots = true;                // draw PNG plots with gnuplot (when it is installed)
  std::string examples_dir;         // where examples/*.json are read from
  std::string command_line;         // how the run was started, for the summary
};

// A problem with what the user gave (an --examples folder without the examples, an --out folder
// that cannot be written), as opposed to a bug: the CLI reports it as bad input (exit 1).
struct BenchInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline const std::vector<std::string> kSections = {"frames", "accuracy", "interp", "compile", "culling", "physics"};

// Median and spread of repeated measurements (seconds, or whatever was measured).
struct Sample {
  double median = 0, min = 0, max = 0;
  int runs = 0;
};
Sample summarize(std::vector<double> values);

// Runs `once` `warmup` times untimed, then at least `min_runs` timed, more (up to `max_runs`) while
// the timed total stays under `budget_seconds`: slow configurations get fewer repeats, never fewer
// than min_runs.
Sample time_repeated(const std::function<void()>& once, int warmup, int min_runs, int max_runs, double budget_seconds);

// Times two alternatives alternately (a, b, a, b, ...), so a slow spell of a shared machine hits
// both alike and their ratio stays honest; the same repeat rules as time_repeated, on the pair.
std::pair<Sample, Sample> time_interleaved(const std::function<void()>& a, const std::function<void()>& b, int warmup,
                                           int min_runs, int max_runs, double budget_seconds);

// The same for any number of alternatives, timed round-robin (a, b, c, a, b, c, ...).
std::vector<Sample> time_interleaved_all(const std::vector<std::function<void()>>& alternatives, int warmup, int min_runs,
                                         int max_runs, double budget_seconds);

// A CSV file written row by row (values are written as given; a cell holding a comma, a quote or a
// newline is refused as an internal error, since nothing here quotes).
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void row(const std::vector<std::string>& cells);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::size_t columns_;
};

std::string num(double v, int significant = 6);

// Writes a whole text file; throws BenchInputError when it cannot.
void write_text_file(const std::string& path, const std::string& text);  // shortest readable form for tables and CSV

// Progress for long runs: "[section i/n] what ... result", flushed at once.
class Progress {
 public:
  Progress(std::ostream& out, std::string section, int total) : out_(out), section_(std::move(section)), total_(total) {}
  void step(const std::string& what);
  void done(const std::string& result);

 private:
  std::ostream& out_;
  std::string section_;
  int total_, index_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Reads examples/NAME.json from o.examples_dir, applies `edit` to its JSON, validates it. Throws
// BenchInputError with the diagnostics when it does not load.
Scene load_example(const BenchOptions& o, const std::string& name, const std::function<void(nlohmann::json&)>& edit = {});
// A param of the bouncy balls example that the ball benchmarks read (visible_size, blending);
// BenchInputError when the scene has none of that name.
const Param& balls_param(const Scene& balls, const char* name);

// One line describing the machine: CPU model and hardware threads (for the report's header).
std::string machine_description();

}  // namespace sdfc::bench
