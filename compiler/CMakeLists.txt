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
  passes/pipeline.cpp
  eval/eval.cpp
  check/tolerance.cpp
  check/sample_points.cpp
  check/differential.cpp
  check/random_scene.cpp
  check/shrink.cpp
  glsl/emit.cpp
  glsl/kinds_glsl.cpp
  glsl/union_tables.cpp
  glsl/full_shader.cpp
  glsl/targets.cpp
  glsl/validate_glslang.cpp
  driver.cpp
)
target_include_directories(sdfc_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sdfc_compiler PUBLIC SDFC_VERSION="${PROJECT_VERSION}")
target_link_libraries(sdfc_compiler PUBLIC nlohmann_json::nlohmann_json glm::glm
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits Threads::Threads)
# The CPU evaluator is the oracle the shaders are tested against: no fast-math, no fused
# multiply-add contraction, so it computes exactly the float operations it spells out.
set_source_files_properties(eval/eval.cpp passes/constant_fold.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-fast-math")
