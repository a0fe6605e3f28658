#!/usr/bin/env bash
# The compiler as a library (README, "Use it from C++"): configure the compiler-only build (no
# runtime packages needed), build and install it into a temporary prefix, then build a consumer
# project outside the tree with find_package(sdfc) and run it. Exit 0 when the consumer prints a
# validated sceneSDF.
set -euo pipefail
if [[ "${1:-}" == "--list-test-names-only" ]]; then echo "find_package_consumer"; exit 0; fi
src="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/sdfc-install.XXXXXX")"
trap 'rm -rf "$work"' EXIT
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$src" -B "$work/build" -DSDFC_COMPILER_ONLY=ON -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
# A compiler-only tree has no runtime, CLI, check or test targets (sdfc_glsl, a compiler layer, is
# not sdfc_gl: whole names only).
if grep -qE "\b(sdfc_gl|sdfc_viewer|sdfc_check|test_[a-z_]+)\b" "$work/build/Makefile" 2>/dev/null; then
  echo "run.sh: the compiler-only build has runtime or test targets"; exit 1
fi
cmake --build "$work/build" -j "$jobs" >"$work/build.log" 2>&1 || { tail -50 "$work/build.log"; exit 1; }
cmake --install "$work/build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || { cat "$work/install.log"; exit 1; }
test -f "$work/prefix/include/sdfc/driver.h" || { echo "run.sh: headers not installed under include/sdfc"; exit 1; }
test -f "$work/prefix/include/sdfc/kind_ids.h" || { echo "run.sh: the generated kind_ids.h is not installed"; exit 1; }
# The check layer (the differential check and the fuzzing support) is not part of the package.
if [[ -e "$work/prefix/include/sdfc/check" ]]; then echo "run.sh: the check layer's headers were installed"; exit 1; fi
test -f "$work/prefix/lib/cmake/sdfc/sdfcConfig.cmake" || test -f "$work/prefix/lib/x86_64-linux-gnu/cmake/sdfc/sdfcConfig.cmake" ||
  { echo "run.sh: no package config installed"; find "$work/prefix" -name '*.cmake'; exit 1; }
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log"; exit 1; }
cmake --build "$work/consumer" -j "$jobs" >>"$work/consumer.log" 2>&1 || { tail -50 "$work/consumer.log"; exit 1; }
"$work/consumer/consumer" >"$work/out.glsl"
grep -q "float sceneSDF(vec3 p)" "$work/out.glsl" || { echo "run.sh: the consumer printed no sceneSDF"; cat "$work/out.glsl"; exit 1; }
grep -q "for glsl300es" "$work/out.glsl" || { echo "run.sh: not the glsl300es target"; exit 1; }
echo "run.sh: installed, found with find_package(sdfc) and used by a consumer"
