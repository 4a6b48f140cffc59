# libFuzzer harnesses, one per input surface (targets.h). The libraries are instrumented for
# coverage and checked by AddressSanitizer + UBSan; only the harness links libFuzzer's main.
# Configured by scripts/fuzz (CXX=clang++, -DFLEXMBD_FUZZ=ON, tests and benchmarks off).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FLEXMBD_FUZZ needs clang: configure with CXX=clang++")
endif()

set(FUZZ_CHECKS address,undefined)
set(FUZZ_LIB_FLAGS -fsanitize=fuzzer-no-link,${FUZZ_CHECKS} -fno-sanitize-recover=undefined)

# Every library source gets coverage and ASan. UBSan doubles the compile time of the Eigen-heavy
# engine (ancf_beam.cpp: 14 s against 7 s with ASan alone), so by default it checks the code
# that reads input and sizes models (readers, expressions, the loader, the size estimates, the
# descriptors, the modes-file basis, the server), and the rest of the engine is built at -O0
# with ASan only: the build fits CI (scripts/fuzz). FLEXMBD_FUZZ_UBSAN_ALL checks everything.
option(FLEXMBD_FUZZ_UBSAN_ALL "UBSan and -O1 in the whole engine too (slower to build)" OFF)
foreach(lib flexmbd_core flexmbd_server)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address)
endforeach()
set(input_sources ${SERVER_SOURCES})
list(APPEND input_sources ${CORE_SOURCES})
list(FILTER input_sources INCLUDE REGEX
     "/server/|/core/(io|math|model)/|/core/model_loader|/core/analysis/model_size|descriptor|/core/bodies/registry|/core/bodies/modal/modes_file")
set(engine_sources ${CORE_SOURCES})
list(REMOVE_ITEM engine_sources ${input_sources})
set_source_files_properties(${input_sources} DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES
                            COMPILE_OPTIONS "-fsanitize=undefined;-fno-sanitize-recover=undefined")
if(FLEXMBD_FUZZ_UBSAN_ALL)
  set_source_files_properties(${engine_sources} DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES
                              COMPILE_OPTIONS "-fsanitize=undefined;-fno-sanitize-recover=undefined")
else()
  set_source_files_properties(${engine_sources} DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES
                              COMPILE_OPTIONS "-O0")
endif()

# The harness bodies, shared with the regression test of the normal build
# (tests/fuzz/test_fuzz_regressions.cpp).
add_library(flexmbd_fuzz_targets STATIC targets.cpp)
target_include_directories(flexmbd_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexmbd_fuzz_targets PUBLIC flexmbd_server PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(flexmbd_fuzz_targets PRIVATE ${FUZZ_LIB_FLAGS} -Wall -Wextra)
target_compile_definitions(flexmbd_fuzz_targets PRIVATE
  FLEXMBD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# fuzz_model, fuzz_modes, ...: harness.cpp with the entry point of one target.
foreach(name model modes frd expression csv rest stream)
  add_executable(fuzz_${name} harness.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE FLEXMBD_FUZZ_TARGET=${name})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${FUZZ_CHECKS}
                         -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${FUZZ_CHECKS})
  target_link_libraries(fuzz_${name} PRIVATE flexmbd_fuzz_targets)
endforeach()
