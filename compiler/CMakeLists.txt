# The compiler library: one folder per layer (support → catalogue → scene → ir → passes → glsl),
# the CPU reference evaluator beside it, and the CLI on top.
add_library(sdfc_compiler STATIC
  support/diagnostics.cpp
  support/float_format.cpp
  catalogue/catalogue.cpp
  catalogue/docs.cpp
  catalogue/bounds_rules.cpp
  scene/read_json.cpp
  scene/validate.cpp
  scene/validate_params.cpp
  scene/validate_nodes.cpp
  scene/validate_fields.cpp
  scene/validate_rules.cpp
  scene/validate_graph.cpp
  scene/render_settings.cpp
  scene/physics_settings.cpp
  scene/json_checks.cpp
  ir/ir.cpp
  ir/print.cpp
  ir/lower.cpp
  passes/constant_fold.cpp
  passes/simplify.cpp
  passes/dead_nodes.cpp
  passes/lipschitz.cpp
  passes/bounds.cpp
  passes/culling.cpp
  passes/without_params.cpp
  passes/without_colour.cpp
  passes/turn_reach.cpp
  passes/pipeline.cpp
  web/web_export.cpp
  eval/eval.cpp
  check/tolerance.cpp
  check/sample_points.cpp
  check/differential.cpp
  check/random_scene.cpp
  check/shrink.cpp
  glsl/emit.cpp
  glsl/kinds_glsl.cpp
  glsl/union_tables.cpp
  glsl/loop_bound.cpp
  glsl/full_shader.cpp
  glsl/targets.cpp
  glsl/validate_glslang.cpp
  driver.cpp
)
# Installed, the headers keep this folder's layout under include/sdfc: consumers write
# #include <sdfc/driver.h>, and the headers' own includes ("glsl/emit.h") resolve in include/sdfc.
target_include_directories(sdfc_compiler PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/sdfc>)
set_target_properties(sdfc_compiler PROPERTIES EXPORT_NAME compiler)
add_library(sdfc::compiler ALIAS sdfc_compiler)
target_compile_definitions(sdfc_compiler PUBLIC SDFC_VERSION="${PROJECT_VERSION}")
target_link_libraries(sdfc_compiler PUBLIC nlohmann_json::nlohmann_json glm::glm
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits Threads::Threads)
# The CPU evaluator is the oracle the shaders are tested against: no fast-math, no fused
# multiply-add contraction, so it computes exactly the float operations it spells out.
set_source_files_properties(eval/eval.cpp passes/constant_fold.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-fast-math")

# `cmake --install`: the library, its headers and a package config, so that an engine's CMake project
# finds it with find_package(sdfc) and links sdfc::compiler (README, "Use it from C++").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS sdfc_compiler EXPORT sdfcTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sdfc
        FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE)
install(EXPORT sdfcTargets NAMESPACE sdfc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sdfc)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/sdfcConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sdfcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sdfc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sdfcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sdfcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sdfcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sdfc)
