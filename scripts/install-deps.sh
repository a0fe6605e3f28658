#!/usr/bin/env bash
# Installs the Debian 12 packages sdfc needs to build (and, with --with-tests, to test, the fuzzers
# and the sanitizer build included; with --with-fuzz, only what the fuzzers add; with --with-bench,
# to draw the benchmark plots), and nothing when all are present.
# Idempotent: it asks dpkg what is missing first, and runs apt-get (after apt-get update) only then.
set -euo pipefail

build_packages=(
  build-essential cmake pkg-config
  libglm-dev nlohmann-json3-dev glslang-dev glslang-tools spirv-tools
  libglfw3-dev libbullet-dev libimgui-dev libepoxy-dev libstb-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
)
# clang 14 and its runtime libraries (libFuzzer, ASan, UBSan: libclang_rt.fuzzer-x86_64.a is in
# libclang-rt-14-dev) for the fuzz targets, scripts/fuzz.sh; g++'s sanitizers come with build-essential.
fuzz_packages=(clang-14 libclang-rt-14-dev)
# python3-jsonschema: the schema test (tests/schema/check_schema.py) validates with it; chromium:
# the web test (tests/web/check_web.py) draws the --html page and the --module harness with it;
# nodejs: test_cli parses and imports the --module and --html scripts with node.
test_packages=(catch2 xvfb xauth gnuplot-nox python3-jsonschema chromium nodejs "${fuzz_packages[@]}")
bench_packages=(gnuplot-nox)  # `sdfc bench` draws its plots with gnuplot

want=("${build_packages[@]}")
case "${1:-}" in
  "") ;;
  --with-tests) want+=("${test_packages[@]}") ;;
  --with-fuzz) want+=("${fuzz_packages[@]}") ;;
  --with-bench) want+=("${bench_packages[@]}") ;;
  *) echo "usage: install-deps.sh [--with-tests | --with-fuzz | --with-bench]" >&2; exit 2 ;;
esac

missing=()
for pkg in "${want[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#want[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
