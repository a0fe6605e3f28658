#!/bin/sh
# Builds and runs the one-source prototype against a built checkout; not part of the main build.
#   docs/design/one_source/build.sh [SRC_DIR] [BUILD_DIR] [OUT_DIR] [points] [--check-only]
# SRC_DIR: the checkout whose compiler/eval/kinds_cpu.h is traced (default: this one); BUILD_DIR: its
# build with the targets sdfc_gl and sdfc_compiler built (default: SRC_DIR/build). Prints the table
# of docs/design/one-source-bodies.md, then compiles each GLSL body with glslangValidator and counts
# its SPIR-V after spirv-opt -O.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=${1:-$(cd "$here/../../.." && pwd)}
build=${2:-$src/build}
out=${3:-$build/one_source}
points=${4:-1048576}
mode=${5:-}
mkdir -p "$out"
g++ -std=c++20 -O2 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion \
  -I"$here" -I"$src/compiler" -I"$src/runtime" "$here/one_source.cpp" -o "$out/one_source" \
  "$build/runtime/libsdfc_gl.a" "$build/compiler/libsdfc_compiler.a" -lepoxy -lEGL \
  -lSPIRV -lglslang -lMachineIndependent -lOGLCompiler -lOSDependent -lGenericCodeGen \
  -lSPIRV-Tools-opt -lSPIRV-Tools -lSPIRV-Tools-link -lglslang-default-resource-limits
"$out/one_source" "$out" "$points" $mode
[ -n "$mode" ] && exit 0
command -v glslangValidator >/dev/null || { echo "glslangValidator not installed: GLSL not validated"; exit 0; }
echo
echo "glslangValidator $(glslangValidator --version | sed -n 's/^Glslang Version: //p'); SPIR-V after spirv-opt -O, in a main that calls the body once on uniforms:"
printf '%-17s %-10s %6s %6s %7s %8s\n' kind form valid instrs branch select
for f in "$out"/*.glsl; do
  base=$(basename "$f" .glsl); kind=${base%.*}; form=${base#*.}
  frag="$out/$base.frag"
  { echo "#version 450"; echo "layout(location = 0) out float o;"
    echo "layout(binding = 0) uniform U { vec4 p; vec4 b; vec4 s; };"
    [ "$form" = hand ] && cat "$out/sdfc_length.dep"
    cat "$f"
    case $kind in
      sdfc_sphere) call="sdfc_sphere(p.xyz, s.x)";;
      sdfc_box) call="sdfc_box(p.xyz, b.xyz)";;
      sdfc_capped_cone) call="sdfc_capped_cone(p.xyz, s.x, s.y, s.z)";;
      sdfc_octahedron) call="sdfc_octahedron(p.xyz, s.x)";;
    esac
    echo "void main() { o = $call; }"; } > "$frag"
  if glslangValidator -G -o "$out/$base.spv" "$frag" >"$out/$base.log" 2>&1; then valid=yes; else valid=NO; fi
  spirv-opt -O "$out/$base.spv" -o "$out/$base.opt.spv" && spirv-dis "$out/$base.opt.spv" > "$out/$base.opt.txt"
  printf '%-17s %-10s %6s %6s %7s %8s\n' "$kind" "$form" "$valid" "$(grep -c ' = Op' "$out/$base.opt.txt")" \
    "$(grep -c 'OpBranchConditional' "$out/$base.opt.txt")" "$(grep -c 'OpSelect' "$out/$base.opt.txt")"
done
