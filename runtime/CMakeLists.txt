# The runtime: for now the headless GL evaluator that runs generated GLSL on the GPU (Mesa llvmpipe
# in CI). libepoxy loads EGL and GL at run time, so nothing here links a vendor's libGL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy egl)

add_library(sdfc_gl STATIC gl/headless_gl.cpp gl/shader_check.cpp)
target_include_directories(sdfc_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_gl PUBLIC sdfc_compiler PkgConfig::EPOXY)

# Headless images: the CPU twin of the full shader, and PNG output (stb_image_write, from libstb).
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(sdfc_render STATIC render/cpu_renderer.cpp)
target_include_directories(sdfc_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_render PUBLIC sdfc_compiler PRIVATE PkgConfig::STB Threads::Threads)
set_source_files_properties(render/cpu_renderer.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-fast-math")
