#!/usr/bin/env bash
# Installs the Debian 12 packages sdfc needs to build (and, with --with-tests, to test; with
# --with-bench, to draw the benchmark plots), and nothing when all are present.
# Idempotent: it asks dpkg what is missing first, and runs apt-get (after apt-get update) only then.
set -euo pipefail

build_packages=(
  build-essential cmake pkg-config
  libglm-dev nlohmann-json3-dev glslang-dev glslang-tools spirv-tools
  libglfw3-dev libbullet-dev libimgui-dev libepoxy-dev libstb-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
)
test_packages=(catch2 xvfb xauth gnuplot-nox)
bench_packages=(gnuplot-nox)  # `sdfc bench` draws its plots with gnuplot

want=("${build_packages[@]}")
case "${1:-}" in
  "") ;;
  --with-tests) want+=("${test_packages[@]}") ;;
  --with-bench) want+=("${bench_packages[@]}") ;;
  *) echo "usage: install-deps.sh [--with-tests | --with-bench]" >&2; exit 2 ;;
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
