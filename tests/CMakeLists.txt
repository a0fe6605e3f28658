find_package(Catch2 2 REQUIRED)
include(Catch)

# One test binary per layer; catch_discover_tests registers every TEST_CASE with ctest by name.
# Every entry runs with --warn=NoTests (one argument, so tools that read the spec from the arguments not starting with "-" see only the spec), so an entry whose spec matches no test case fails instead of passing
# with "No tests ran"; test names carry no `,` or `;` (ctest splits at `;`, Catch2 reads `,` as "or").
# Every entry runs inside the source_tree fixture (the end of this file): tests write under the build
# tree only, and a change to the source tree fails the suite.
set(SDFC_TREE_FIXTURE FIXTURES_REQUIRED source_tree)

add_library(sdfc_test_support STATIC support/test_main.cpp support/scene_samples.cpp support/test_util.cpp)
target_include_directories(sdfc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_test_support PUBLIC sdfc_compiler sdfc_check Catch2::Catch2)
target_compile_definitions(sdfc_test_support PUBLIC
  SDFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SDFC_BINARY="$<TARGET_FILE:sdfc>")

foreach(suite diagnostics ir passes glsl golden examples catalogue support cli web_outputs lipschitz bounds rules_worst_case random_scene deep_graphs primitives colour)
  add_executable(test_${suite} ${suite}_test.cpp)
  target_link_libraries(test_${suite} PRIVATE sdfc_test_support)
  # The pass and evaluator tests compare float results: no contraction here either.
  target_compile_options(test_${suite} PRIVATE -ffp-contract=off)
  add_dependencies(test_${suite} sdfc)
  catch_discover_tests(test_${suite} TEST_PREFIX "${suite}." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})
endforeach()

# The physics runtime (Bullet): no GL needed.
add_executable(test_physics physics_test.cpp physics_scene_test.cpp)
target_link_libraries(test_physics PRIVATE sdfc_test_support sdfc_physics)
target_compile_options(test_physics PRIVATE -ffp-contract=off)
add_dependencies(test_physics sdfc)
catch_discover_tests(test_physics TEST_PREFIX "physics." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})

# The CPU renderer on its own (geometry, double precision): no GL needed.
add_executable(test_cpu_renderer cpu_renderer_test.cpp)
target_link_libraries(test_cpu_renderer PRIVATE sdfc_test_support sdfc_render)
target_compile_options(test_cpu_renderer PRIVATE -ffp-contract=off)
add_dependencies(test_cpu_renderer sdfc)
catch_discover_tests(test_cpu_renderer TEST_PREFIX "cpu_renderer." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})

# Suites that run generated GLSL on the headless GL evaluator (EGL surfaceless; Mesa llvmpipe in CI).
foreach(suite gl differential numerics fuzz render union_tables local_factors march)
  add_executable(test_${suite} ${suite}_test.cpp)
  target_link_libraries(test_${suite} PRIVATE sdfc_test_support sdfc_gl sdfc_render)
  target_compile_options(test_${suite} PRIVATE -ffp-contract=off)
  add_dependencies(test_${suite} sdfc)
  catch_discover_tests(test_${suite} TEST_PREFIX "${suite}." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})
endforeach()

# The benchmark harness (bench/): its metrics, its baselines, and `sdfc bench --quick` end to end.
add_executable(test_bench bench_test.cpp)
target_link_libraries(test_bench PRIVATE sdfc_test_support sdfc_bench)
add_dependencies(test_bench sdfc)
catch_discover_tests(test_bench TEST_PREFIX "bench." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})

# The viewer: sdfc_viewer_demo in a window under Xvfb (xvfb-run), its screenshots read back with
# stb_image; and the viewer library's GL-free scene state.
find_package(PkgConfig REQUIRED)
pkg_check_modules(VIEWER_TEST_STB REQUIRED IMPORTED_TARGET stb)
add_executable(test_viewer viewer_test.cpp)
target_link_libraries(test_viewer PRIVATE sdfc_test_support sdfc_viewer PkgConfig::VIEWER_TEST_STB)
add_dependencies(test_viewer sdfc_viewer_demo)
target_compile_definitions(test_viewer PRIVATE SDFC_VIEWER_BINARY="$<TARGET_FILE:sdfc_viewer_demo>")
catch_discover_tests(test_viewer TEST_PREFIX "viewer." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})

# The fuzz targets' entry functions (tests/fuzz/) without libFuzzer: every saved regression input and
# the seed corpus replayed in every build (docs/fuzzing.md).
add_executable(test_fuzz_regressions fuzz/regression_test.cpp fuzz/fuzz_entries.cpp)
target_link_libraries(test_fuzz_regressions PRIVATE sdfc_test_support)
target_include_directories(test_fuzz_regressions PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_compile_options(test_fuzz_regressions PRIVATE -ffp-contract=off)
add_dependencies(test_fuzz_regressions sdfc)
catch_discover_tests(test_fuzz_regressions TEST_PREFIX "fuzz_regressions." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})

# The compiler as an installed library: a compiler-only build installed into a temporary prefix and
# used by a project outside the tree through find_package(sdfc) (tests/install/run.sh; minutes).
add_test(NAME install.find_package_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh)
# A high cost makes ctest -j start it first, beside the other suites, rather than last and alone.
set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 1800 COST 10000)

# No ctest entry may run nothing: every registered entry's Catch2 spec must match a test case.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME ctest_entries.every_entry_matches_a_test_case
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_ctest_entries.py --build-dir=${CMAKE_BINARY_DIR})

# The JSON Schema against the compiler, through an independent validator (python3-jsonschema):
# tests/schema/check_schema.py says what each folder of cases must do.
# Scripts run whole, like install/run.sh: no arguments (a checker of ctest entries would read them
# as a Catch2 spec), the sdfc binary in SDFC_BINARY.
add_test(NAME schema.validator_and_compiler_agree COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py)
set_tests_properties(schema.validator_and_compiler_agree PROPERTIES TIMEOUT 300 ENVIRONMENT "SDFC_BINARY=$<TARGET_FILE:sdfc>")

# The web page and ES module (sdfc compile --html, --module) in headless Chromium against sdfc render
# (tests/web/check_web.py). Skipped, with its reason, where Chromium is missing or cannot start.
add_test(NAME web.pages_draw_what_render_draws COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web/check_web.py)
set_tests_properties(web.pages_draw_what_render_draws PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 COST 5000
                     ENVIRONMENT "SDFC_BINARY=$<TARGET_FILE:sdfc>")

# A host of our own in C (tests/host/): the glsl410 snippet and its --uniforms JSON, nothing of sdfc's
# source, drawn on EGL surfaceless and held to sdfc render's image (tests/host/check_host.py).
enable_language(C)
pkg_check_modules(HOST_EPOXY REQUIRED IMPORTED_TARGET epoxy egl)
add_executable(sdfc_test_host host/host.c host/json.c)
set_target_properties(sdfc_test_host PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(sdfc_test_host PRIVATE PkgConfig::HOST_EPOXY m)
add_dependencies(sdfc_test_host sdfc)
# The uniforms JSON's host-facing fields against the generated code on every target.
add_executable(test_host_uniforms host/uniforms_json_test.cpp)
target_link_libraries(test_host_uniforms PRIVATE sdfc_test_support)
add_dependencies(test_host_uniforms sdfc)
catch_discover_tests(test_host_uniforms TEST_PREFIX "host." EXTRA_ARGS --warn=NoTests PROPERTIES ${SDFC_TREE_FIXTURE})
add_test(NAME host.draws_what_render_draws COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host/check_host.py)
set_tests_properties(host.draws_what_render_draws PROPERTIES TIMEOUT 900 ENVIRONMENT
  "SDFC_BINARY=$<TARGET_FILE:sdfc>;SDFC_TEST_HOST=$<TARGET_FILE:sdfc_test_host>;SDFC_HOST_WORK=${CMAKE_CURRENT_BINARY_DIR}/host-out")

# The layers (issue 27): every #include of compiler/ against the sdfc_layer links of
# compiler/CMakeLists.txt, and a probe of the passes layer that includes eval/eval.h, which the build
# must refuse (each layer sees only the headers of what it links).
add_test(NAME layers.includes_follow_the_layer_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/source_tree/layers.py
  --source-dir=${PROJECT_SOURCE_DIR})
add_test(NAME layers.layers_script_finds_an_upward_include COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/source_tree/layers.py
  --source-dir=${PROJECT_SOURCE_DIR} --self-test)
add_library(sdfc_layering_probe OBJECT EXCLUDE_FROM_ALL source_tree/upward_include_probe.cpp)
target_link_libraries(sdfc_layering_probe PRIVATE sdfc_passes)
add_test(NAME layers.an_upward_include_fails_the_build COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/source_tree/upward_include.py
  --build-dir=${PROJECT_BINARY_DIR})

# The source tree before and after the suite (tests/source_tree/guard.py): every entry above requires
# the fixture, so ctest runs the snapshot first and the comparison after the last of them. Keep this
# block at the end of the file: it gives the fixture to every add_test entry registered before it.
set(SDFC_TREE_SNAPSHOT ${CMAKE_CURRENT_BINARY_DIR}/source_tree_snapshot.txt)
get_property(SDFC_SCRIPT_TESTS DIRECTORY PROPERTY TESTS)
set_tests_properties(${SDFC_SCRIPT_TESTS} PROPERTIES FIXTURES_REQUIRED source_tree)
add_test(NAME source_tree.snapshot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/source_tree/guard.py)
add_test(NAME source_tree.unchanged_by_the_suite COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/source_tree/guard.py)
set_tests_properties(source_tree.snapshot PROPERTIES FIXTURES_SETUP source_tree
  ENVIRONMENT "SDFC_TREE_GUARD=snapshot;SDFC_SOURCE_DIR=${PROJECT_SOURCE_DIR};SDFC_TREE_SNAPSHOT=${SDFC_TREE_SNAPSHOT}")
set_tests_properties(source_tree.unchanged_by_the_suite PROPERTIES FIXTURES_CLEANUP source_tree
  ENVIRONMENT "SDFC_TREE_GUARD=compare;SDFC_SOURCE_DIR=${PROJECT_SOURCE_DIR};SDFC_TREE_SNAPSHOT=${SDFC_TREE_SNAPSHOT}")
