# A project outside sdfc's tree that uses the installed compiler, as an engine's build would
# (tests/install/run.sh builds it against a temporary prefix).
cmake_minimum_required(VERSION 3.25)
project(sdfc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(sdfc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sdfc::compiler)
