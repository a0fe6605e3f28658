#!/usr/bin/env bash
# Every test on a fresh Debian 12 machine: install what is missing (test packages included),
# build, and run the whole suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --with-tests
bash scripts/build.sh -DSDFC_BUILD_TESTS=ON
cd build
ctest --output-on-failure -j"$(nproc)"
