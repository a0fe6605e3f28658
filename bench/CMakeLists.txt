add_executable(sdfc_bench_compile compile_bench.cpp)
target_link_libraries(sdfc_bench_compile PRIVATE sdfc_compiler)

add_executable(sdfc_bench_interp interp_bench.cpp)
target_link_libraries(sdfc_bench_interp PRIVATE sdfc_compiler)
target_compile_definitions(sdfc_bench_interp PRIVATE SDFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The baseline is a plain -O2 build of the same arithmetic, no contraction (like the interpreter).
target_compile_options(sdfc_bench_interp PRIVATE -O2 -ffp-contract=off)
