#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build, and compile the seed
# report's fractal scene to GLSL (printed to standard output).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
echo "== build/sdfc compile examples/fractal.json" >&2
build/sdfc compile examples/fractal.json
