cmake_minimum_required(VERSION 3.25)
project(sdfc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# The CLI lands at build/sdfc, as the README promises.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# The test command builds with warnings as errors (scripts/test.sh): a warning fails CI.
option(SDFC_WERROR "Treat compiler warnings as errors" OFF)
if(SDFC_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitizers for the whole build, tests included (docs/fuzzing.md): -DSDFC_SANITIZE=address,undefined.
# Undefined behaviour stops the program (no recovery), so a test that hits it fails.
set(SDFC_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
if(SDFC_SANITIZE)
  add_compile_options(-fsanitize=${SDFC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SDFC_SANITIZE})
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)          # glslang's config uses Threads::Threads without finding it
find_package(glslang CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)

add_subdirectory(compiler)
if(SDFC_SANITIZE MATCHES "undefined")
  # Debian's glslang is built without RTTI: UBSan's vptr check needs typeinfo of its classes.
  set_property(SOURCE compiler/glsl/validate_glslang.cpp DIRECTORY compiler APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

# The compiler alone (library, headers, package config) for engines that take the generated GLSL:
# needs glslang, nlohmann-json and GLM only; no runtime, CLI, benchmarks or tests.
option(SDFC_COMPILER_ONLY "Build and install only the compiler library (no runtime, CLI or tests)" OFF)
if(SDFC_COMPILER_ONLY)
  return()
endif()
add_subdirectory(runtime)

# The CLI fronts both layers: it compiles (compiler/) and runs shaders headless (runtime/).
add_executable(sdfc compiler/cli/main.cpp compiler/cli/cli_args.cpp compiler/cli/compile_command.cpp
  compiler/cli/inspect_commands.cpp compiler/cli/check_commands.cpp compiler/cli/run_commands.cpp)
target_link_libraries(sdfc PRIVATE sdfc_compiler sdfc_check sdfc_gl sdfc_render sdfc_viewer sdfc_physics sdfc_bench)
# The CLI's own headers ("cli/commands.h"), as each compiler layer sees its own (compiler/CMakeLists.txt).
file(MAKE_DIRECTORY ${SDFC_LAYER_ROOT}/cli)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/compiler/cli ${SDFC_LAYER_ROOT}/cli/cli SYMBOLIC)
target_include_directories(sdfc PRIVATE ${SDFC_LAYER_ROOT}/cli)
# `sdfc bench` reads the example scenes from the checkout unless --examples says otherwise.
target_compile_definitions(sdfc PRIVATE SDFC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
install(TARGETS sdfc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

option(SDFC_BUILD_TESTS "Build the Catch2 test suite" ON)
if(SDFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)

# libFuzzer targets over the compiler (tests/fuzz/, docs/fuzzing.md); clang only.
option(SDFC_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
if(SDFC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
