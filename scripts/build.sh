#!/usr/bin/env bash
# Configures and builds sdfc into build/ (the CLI is build/sdfc).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
cmake --build build -j"$(nproc)"
