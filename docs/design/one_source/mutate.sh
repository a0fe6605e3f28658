#!/bin/sh
# The mutation evidence of docs/design/one-source-bodies.md: each slip below is put into a copy of
# the checkout's compiler/eval/kinds_cpu.h, the copy built, and then run (1) the CPU-only tests that
# are all a single source would have (tests/primitives_test.cpp, tests/lipschitz_test.cpp) and (2)
# the differential check with the hand-written GLSL ("hand": two bodies, the slip in one) and with
# GLSL traced from the slipped body ("paths": one source, the slip in both). Not part of the build.
#   docs/design/one_source/mutate.sh [NAME...]     (default: every mutation; results in build/mut/)
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
export CCACHE_BASEDIR=/work CCACHE_NOHASHDIR=1 CCACHE_DIR=${CCACHE_DIR:-/work/.ccache}
mutation() {  # name, then the sed expression that makes the slip
  case $1 in
    cone_radii) echo 's/q.y < T(0) ? r1 : r2/q.y < T(0) ? r2 : r1/';;
    cone_k2_sign) echo 's/V2<T> k2(r2 - r1, T(2) \* h);/V2<T> k2(r1 - r2, T(2) * h);/';;
    cone_inside_or) echo 's/(cb.x < T(0) \&\& ca.y < T(0))/(cb.x < T(0) || ca.y < T(0))/';;
    cone_far_scale) echo 's/sqrt_(min_(dot(sa, sa), dot(sb, sb))) \* lit<T>(0x1p66)/sqrt_(min_(dot(sa, sa), dot(sb, sb))) * lit<T>(0x1p65)/';;
    octa_slope) echo 's/lit<T>(0.57735026918962573)/lit<T>(0.5831)/';;
    octa_k_sign) echo 's/T k = clamp(lit<T>(0.5) \* (q.z - q.y + s), T(0), s);/T k = clamp(lit<T>(0.5) * (q.z - q.y - s), T(0), s);/';;
  esac
}
names=${*:-cone_radii cone_k2_sign cone_inside_or cone_far_scale octa_slope octa_k_sign}
# One copy of the checkout, built once; each slip is made in its kinds_cpu.h and the copy rebuilt
# (only what includes it), then the file put back.
tree=$root/build/mut/tree
if [ ! -d "$tree/src" ]; then
  mkdir -p "$tree/src" "$tree/build"
  (cd "$root" && git archive HEAD) | tar -x -C "$tree/src"
fi
kinds=$tree/src/compiler/eval/kinds_cpu.h
cp "$root/compiler/eval/kinds_cpu.h" "$kinds"
cmake -S "$tree/src" -B "$tree/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSDFC_BUILD_TESTS=ON -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
for name in $names; do
  dir=$root/build/mut/$name
  mkdir -p "$dir"
  cp "$root/compiler/eval/kinds_cpu.h" "$kinds"
  sed -i "$(mutation "$name")" "$kinds"
  if diff -q "$root/compiler/eval/kinds_cpu.h" "$kinds" >/dev/null; then echo "$name: the slip did not apply"; continue; fi
  {
    echo "== $name"; diff "$root/compiler/eval/kinds_cpu.h" "$kinds"
    cmake --build "$tree/build" -j2 --target sdfc_gl test_primitives test_lipschitz test_bounds >"$dir/build.log" 2>&1 || { echo "build failed: $dir/build.log"; continue; }
    for t in primitives lipschitz bounds; do
      "$tree/build/test_$t" >"$dir/test_$t.log" 2>&1
      echo "test_$t: exit $? -- $(grep -E '^(test cases|All tests passed)' "$dir/test_$t.log")"
      # The failing test cases, by name (Catch2 prints each between rules of dashes).
      grep -A1 '^-------' "$dir/test_$t.log" | grep -v '^--\|^\.\.\.\|\.cpp:' | sort -u | sed 's/^/  failed: /'
    done
    "$here/build.sh" "$tree/src" "$tree/build" "$dir/one_source" 40000 --check-only 2>&1 | grep -v "^renderer"
  } >"$dir/result.txt" 2>&1
  cat "$dir/result.txt"
done
cp "$root/compiler/eval/kinds_cpu.h" "$kinds"
