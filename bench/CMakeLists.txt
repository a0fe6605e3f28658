# The benchmarks behind `sdfc bench` (docs/benchmarks.md): a library the CLI links, one file per
# section. Not built into the compiler or runtime: nothing there pays for it.
add_library(sdfc_bench STATIC
  bench.cpp bench_support.cpp image_metrics.cpp seed_shaders.cpp
  frames.cpp accuracy.cpp interp.cpp compile.cpp culling.cpp physics.cpp city_scene.cpp)
target_include_directories(sdfc_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_bench PUBLIC sdfc_compiler sdfc_gl sdfc_render sdfc_physics)
# The native baseline is a plain -O2 build of the same arithmetic, no contraction (like the interpreter).
set_source_files_properties(interp.cpp PROPERTIES COMPILE_OPTIONS "-O2;-ffp-contract=off")
