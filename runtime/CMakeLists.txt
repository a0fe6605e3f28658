# The runtime: for now the headless GL evaluator that runs generated GLSL on the GPU (Mesa llvmpipe
# in CI). libepoxy loads EGL and GL at run time, so nothing here links a vendor's libGL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy egl)

add_library(sdfc_gl STATIC gl/context.cpp gl/gl_calls.cpp gl/distance_evaluator.cpp gl/image_renderer.cpp
  gl/shader_check.cpp gl/table_texture.cpp)
target_include_directories(sdfc_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_gl PUBLIC sdfc_compiler sdfc_check PkgConfig::EPOXY)  # shader_check.cpp runs the check

# Headless images: the CPU twin of the full shader, and PNG output (stb_image_write, from libstb).
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(sdfc_render STATIC render/cpu_renderer.cpp)
target_include_directories(sdfc_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_render PUBLIC sdfc_compiler PRIVATE PkgConfig::STB Threads::Threads)
set_source_files_properties(render/cpu_renderer.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-fast-math")

# The interactive viewer (`sdfc view`): GLFW window, Dear ImGui panel, GL through libepoxy. Debian's
# libimgui.a already holds the GLFW and OpenGL 3 backends (the latter with its own GL loader); where
# a libimgui lacks them, the backend sources that libimgui-dev ships as examples are built in.
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # requires stb: stb_image_write comes with it
add_library(sdfc_viewer STATIC viewer/viewer.cpp viewer/camera.cpp viewer/scene_state.cpp viewer/screen_program.cpp)
target_include_directories(sdfc_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# libimgui.a before glfw: the backends in the static archive need GLFW's symbols after them.
target_link_libraries(sdfc_viewer PUBLIC sdfc_compiler sdfc_gl sdfc_physics PkgConfig::IMGUI glfw PkgConfig::EPOXY ${CMAKE_DL_LIBS})

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES ${IMGUI_INCLUDE_DIRS})
set(CMAKE_REQUIRED_LIBRARIES ${IMGUI_LINK_LIBRARIES} glfw ${CMAKE_DL_LIBS})
check_cxx_source_compiles([[
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
int main() { return ImGui_ImplGlfw_InitForOpenGL(nullptr, true) && ImGui_ImplOpenGL3_Init(nullptr); }
]] SDFC_IMGUI_HAS_BACKENDS)
unset(CMAKE_REQUIRED_INCLUDES)
unset(CMAKE_REQUIRED_LIBRARIES)
if(NOT SDFC_IMGUI_HAS_BACKENDS)
  find_path(SDFC_IMGUI_BACKEND_DIR imgui_impl_glfw.cpp REQUIRED
            PATHS /usr/share/doc/libimgui-dev/examples/backends /usr/share/imgui/backends /usr/src/imgui/backends)
  target_sources(sdfc_viewer PRIVATE ${SDFC_IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp ${SDFC_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  target_include_directories(sdfc_viewer SYSTEM PRIVATE ${IMGUI_INCLUDEDIR}/backends)
  set_source_files_properties(${SDFC_IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp ${SDFC_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp
                              PROPERTIES COMPILE_OPTIONS "-w")
endif()

add_executable(sdfc_viewer_demo viewer/demo_main.cpp)
target_link_libraries(sdfc_viewer_demo PRIVATE sdfc_viewer)

# The physics runtime (`sdfc simulate`, `render --time`): Bullet, found through Debian's pkg-config file
# (its CMake config names relative include paths).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
add_library(sdfc_physics STATIC physics/world.cpp physics/scene_contact.cpp physics/scene_collider.cpp physics/shader_state.cpp)
target_include_directories(sdfc_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdfc_physics PUBLIC sdfc_compiler PRIVATE PkgConfig::BULLET)
