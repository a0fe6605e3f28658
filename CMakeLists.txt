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

find_package(Threads REQUIRED)          # glslang's config uses Threads::Threads without finding it
find_package(glslang CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)

add_subdirectory(compiler)
add_subdirectory(runtime)

# The CLI fronts both layers: it compiles (compiler/) and runs shaders headless (runtime/).
add_executable(sdfc compiler/cli/main.cpp)
target_link_libraries(sdfc PRIVATE sdfc_compiler sdfc_gl sdfc_render sdfc_viewer sdfc_physics sdfc_bench)
# `sdfc bench` reads the example scenes from the checkout unless --examples says otherwise.
target_compile_definitions(sdfc PRIVATE SDFC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

option(SDFC_BUILD_TESTS "Build the Catch2 test suite" ON)
if(SDFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
