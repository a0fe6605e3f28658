#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build, compile the seed report's
# fractal scene to GLSL (printed), and render it headless to out/fractal.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# The main job needs no test framework: tests stay off here (scripts/test.sh turns them on).
bash scripts/build.sh -DSDFC_BUILD_TESTS=OFF >/dev/null
echo "== build/sdfc compile examples/fractal.json" >&2
build/sdfc compile examples/fractal.json
mkdir -p out
build/sdfc render examples/fractal.json -o out/fractal.png --width 900 --height 900 --stats
echo "== rendered out/fractal.png" >&2
