# The runtime: for now the headless GL evaluator that runs generated GLSL on the GPU (Mesa llvmpipe
# in CI). libepoxy loads EGL and GL at run time, so nothing here links a vendor's libGL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy egl)

add_library(sdfc_gl STATIC gl/headless_gl.cpp gl/shader_check.cpp)
target_include_directories(sdfc_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_gl PUBLIC sdfc_compiler PkgConfig::EPOXY)
