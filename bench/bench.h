#pragma once
// `sdfc bench`: every benchmark section in one run, each figure a ratio against a baseline measured
// in the same run, written as CSV, gnuplot plots and a Markdown summary into one folder.
#include <ostream>

#include "bench_support.h"

namespace sdfc::bench {

// Runs the chosen sections. Returns 0, or 4 when a GL section needs a context that cannot be made
// (the message says why). Throws std::invalid_argument for an unknown section name.
int run_bench(const BenchOptions& options, std::ostream& out, std::ostream& progress);

}  // namespace sdfc::bench
