# libFuzzer targets (docs/fuzzing.md), built with -DSDFC_BUILD_FUZZERS=ON by clang:
#   sdfc_compile_fuzzer  read -> validate -> lower -> optimize -> emit every target -> glslang
#   sdfc_eval_fuzzer     the float interpreter against the double reference, on fuzzed scenes
# Both run with AddressSanitizer and UndefinedBehaviorSanitizer unless SDFC_FUZZ_SANITIZERS is OFF:
# then they are optimized and only coverage-instrumented, about 5 times faster (scripts/fuzz.sh
# --no-sanitizers), for the eval target's long campaigns, whose findings are numbers outside the
# tolerance policy rather than memory errors (docs/fuzzing.md). The rest of the build stays as
# configured: the fuzzers link their own instrumented copy of the compiler library, made from
# the compiler layers' own source lists (with their per-file options), so nothing here repeats them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SDFC_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++-14")
endif()

# -fno-sanitize=function: clang 14 cannot assemble UBSan's function-type check together with
# coverage instrumentation in files with coroutines (the emitter's: "Cannot represent a difference
# across sections"); that check guards calls through mistyped function pointers, which sdfc makes none of.
option(SDFC_FUZZ_SANITIZERS "Build the fuzz targets with ASan and UBSan" ON)
if(SDFC_FUZZ_SANITIZERS)
  set(SDFC_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize=function -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  set(SDFC_FUZZ_LINK_FLAGS -fsanitize=address,undefined)
else()
  set(SDFC_FUZZ_FLAGS -O2 -g)
  set(SDFC_FUZZ_LINK_FLAGS)
endif()

get_target_property(sdfc_compiler_dir sdfc_support SOURCE_DIR)
get_property(sdfc_compiler_sources GLOBAL PROPERTY SDFC_COMPILER_SOURCES)        # every layer's, check's too
get_property(sdfc_compiler_include_dirs GLOBAL PROPERTY SDFC_COMPILER_INCLUDE_DIRS)
set(fuzz_compiler_sources)
foreach(abs IN LISTS sdfc_compiler_sources)
  get_source_file_property(opts ${abs} DIRECTORY ${sdfc_compiler_dir} COMPILE_OPTIONS)
  if(NOT opts)
    set(opts)
  endif()
  # Debian's glslang is built without RTTI: UBSan's vptr check needs typeinfo of its classes.
  if(SDFC_FUZZ_SANITIZERS AND abs MATCHES "validate_glslang\\.cpp$")
    list(APPEND opts -fno-sanitize=vptr)
  endif()
  if(opts)  # -ffp-contract=off on the evaluator and the folder, as in the real library
    set_source_files_properties(${abs} PROPERTIES COMPILE_OPTIONS "${opts}")
  endif()
  list(APPEND fuzz_compiler_sources ${abs})
endforeach()

add_library(sdfc_compiler_fuzz STATIC ${fuzz_compiler_sources} fuzz_entries.cpp)
target_include_directories(sdfc_compiler_fuzz PUBLIC ${sdfc_compiler_include_dirs} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sdfc_compiler_fuzz PUBLIC SDFC_VERSION="${PROJECT_VERSION}")
target_compile_options(sdfc_compiler_fuzz PUBLIC ${SDFC_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_options(sdfc_compiler_fuzz PUBLIC ${SDFC_FUZZ_LINK_FLAGS})
target_link_libraries(sdfc_compiler_fuzz PUBLIC nlohmann_json::nlohmann_json glm::glm
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits Threads::Threads)

foreach(target compile eval)
  add_executable(sdfc_${target}_fuzzer ${target}_fuzzer.cpp)
  target_compile_options(sdfc_${target}_fuzzer PRIVATE -ffp-contract=off)
  target_link_options(sdfc_${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(sdfc_${target}_fuzzer PRIVATE sdfc_compiler_fuzz)
endforeach()
