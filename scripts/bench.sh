#!/usr/bin/env bash
# The benchmarks: installs what is missing (gnuplot included), builds without tests, and runs
# `build/sdfc bench` with the arguments given (default output folder bench-out/). The committed
# report's files come from `bash scripts/bench.sh --out docs/bench` (docs/benchmarks.md).
# E.g. --quick (about 20 s), --only frames,accuracy, --out DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --with-bench
bash scripts/build.sh -DSDFC_BUILD_TESTS=OFF >/dev/null
build/sdfc bench "$@"
