#!/usr/bin/env bash
# The benchmark report: installs what is missing (gnuplot included), builds without tests, and runs
# `build/sdfc bench` into docs/bench/ (CSV, plots, summary.md) — the files docs/benchmarks.md shows.
# Arguments go to `sdfc bench`: e.g. --quick (about 15 s), --only frames,accuracy, --out DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --with-bench
bash scripts/build.sh -DSDFC_BUILD_TESTS=OFF >/dev/null
build/sdfc bench --out docs/bench "$@"
