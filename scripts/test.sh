#!/usr/bin/env bash
# Every test on a fresh Debian 12 machine: install what is missing (test packages included),
# build, and run the whole suite through ctest; then the suites of sdfc's own code built with
# AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/), and a short run of both fuzz targets
# (scripts/fuzz.sh, build-fuzz/). Every stage runs; the script fails if any did.
#   SDFC_SANITIZED=0        skips the sanitized suites (default 1)
#   SDFC_FUZZ_SECONDS=N     fuzzes each target for N seconds (default 30, at most 20,000 inputs from seed 1; 0 skips it)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
bash scripts/install-deps.sh --with-tests
jobs=$(nproc)
failed=()

if bash scripts/build.sh -DSDFC_BUILD_TESTS=ON -DSDFC_WERROR=ON; then
  (cd build && ctest --output-on-failure -j"$jobs") || failed+=("test suite")
else
  failed+=("build")
fi

# The sanitized suites, their binaries, and the CLI they run: only these are built in build-asan.
sanitized_suites=(diagnostics ir passes glsl golden examples catalogue support lipschitz bounds rules_worst_case random_scene deep_graphs primitives colour
  physics cpu_renderer fuzz_regressions)
sanitized_targets=(sdfc)
for s in "${sanitized_suites[@]}"; do sanitized_targets+=("test_$s"); done
sanitized_regex="^($(IFS='|'; echo "${sanitized_suites[*]}"))[.]"

if [[ "${SDFC_SANITIZED:-1}" == 1 ]]; then
  echo "test.sh: the test suite under ASan + UBSan (build-asan)"
  # Without -Werror here: under -fsanitize GCC 12 warns -Wmaybe-uninitialized inside <functional>
  # (std::function in std::regex, through catch.hpp), false positives of the instrumented code; the
  # main build above holds the project's own code to no warnings.
  if cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSDFC_BUILD_TESTS=ON -DSDFC_SANITIZE=address,undefined &&
    cmake --build build-asan -j"$jobs" --target "${sanitized_targets[@]}"; then
    # The suites that run only sdfc's code (compiler, interpreter, physics, CPU renderer, the fuzz
    # regressions): the GL suites and the CLI and bench tests that draw run Mesa's llvmpipe inside
    # the sanitized process, many times slower, and its code is not ours. Leaks: glslang and
    # Bullet keep allocations until exit by design; the suppressions name only such libraries, so a
    # leak in sdfc's own code still fails its test.
    (cd build-asan && ASAN_OPTIONS="strict_string_checks=1" \
      LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0" \
      UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
      ctest --output-on-failure -j"$jobs" --timeout 1800 --no-tests=error \
        -R "$sanitized_regex") ||
      failed+=("sanitized test suite")
  else
    failed+=("sanitized build")
  fi
fi

fuzz_seconds="${SDFC_FUZZ_SECONDS:-30}"
if ((fuzz_seconds > 0)); then
  echo "test.sh: both fuzz targets for ${fuzz_seconds}s each (build-fuzz)"
  # A fixed seed and at most 20,000 inputs per target: the same inputs on every run (a prefix of
  # them where the time runs out first), checked clean by hand, so CI fails on a change, not on luck.
  # Campaigns (docs/fuzzing.md) run random seeds for hours.
  bash scripts/fuzz.sh "$fuzz_seconds" -- -seed=1 -runs=20000 || failed+=("fuzzing")
fi

if ((${#failed[@]})); then
  echo "test.sh: FAILED: ${failed[*]}"
  exit 1
fi
echo "test.sh: all passed"
