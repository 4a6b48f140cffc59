find_package(GTest REQUIRED)
include(GoogleTest)

# tests/ mirrors the folders of core/ and server/, all in one binary. A test file is named
# after the source it tests (test_<source>.cpp); where sources only work together, one file
# tests them through their public face: an element kernel through its body
# (bodies/ancf/test_ancf_*.cpp), a joint's constraint rows through the joints
# (constraints/test_joints.cpp), the force types in forces/test_forces.cpp, the reader's
# helpers through io/test_model_io*.cpp, streaming's scene through server/test_stream.cpp.
# Whole scenes against references are at the top (test_models.cpp, test_andrews_squeezer.cpp)
# and under extremes/; tests/support holds the shared fixtures.
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER TEST_SOURCES EXCLUDE REGEX "/(alloc|slurm)/")

# One test executable from the given sources, its tests registered with ctest.
function(flexmbd_test_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE flexmbd_server GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FLEXMBD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    FLEXMBD_BINARY="$<TARGET_FILE:flexmbd>")
  add_dependencies(${name} flexmbd)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# Under ThreadSanitizer only the tests with threads: the server's (REST, streaming, runs,
# jobs, load, trade-off, CLI), two threads on one model, and a run's thread pool with the
# element loops on it.
if(FLEXMBD_SANITIZE MATCHES "thread")
  set(SERVER_TEST_SOURCES ${TEST_SOURCES})
  list(FILTER SERVER_TEST_SOURCES INCLUDE REGEX
       "/tests/(server/|model/test_model_data\\.cpp$|util/test_thread_pool\\.cpp$|bodies/ancf/test_element_threads\\.cpp$)")
  flexmbd_test_executable(flexmbd_server_tests ${SERVER_TEST_SOURCES})
  return()
endif()

flexmbd_test_executable(flexmbd_tests ${TEST_SOURCES})
# The fuzz harnesses' bodies (fuzz/targets.h), replayed by tests/fuzz/ on the saved inputs.
# (No include folder added: the other test sources keep their compile lines.)
target_sources(flexmbd_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz/targets.cpp)

# Against a real Slurm cluster (scripts/slurm-local): a binary of its own, its tests labelled
# `slurm` (scripts/test runs them with the one-node cluster up; without one they skip, unless
# FLEXMBD_SLURM_REQUIRED=1). Not under the sanitizers.
if(NOT FLEXMBD_SANITIZE)
  add_executable(flexmbd_slurm_tests ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_cluster.cpp)
  target_link_libraries(flexmbd_slurm_tests PRIVATE flexmbd_server GTest::gtest GTest::gtest_main)
  target_include_directories(flexmbd_slurm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(flexmbd_slurm_tests PRIVATE
    FLEXMBD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    FLEXMBD_BINARY="$<TARGET_FILE:flexmbd>")
  add_dependencies(flexmbd_slurm_tests flexmbd)
  gtest_discover_tests(flexmbd_slurm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS slurm)
endif()

# The allocation test counts every malloc, calloc and realloc (-Wl,--wrap) and every operator
# new (replaced in the test), so it has a binary of its own;
# a sanitizer's allocator replaces malloc, so sanitized builds have none.
if(FLEXMBD_SANITIZE)
  return()
endif()
add_executable(flexmbd_alloc_tests ${CMAKE_CURRENT_SOURCE_DIR}/alloc/test_no_allocation.cpp)
target_link_libraries(flexmbd_alloc_tests PRIVATE flexmbd_core GTest::gtest GTest::gtest_main
                      -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
target_include_directories(flexmbd_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(flexmbd_alloc_tests PRIVATE FLEXMBD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(flexmbd_alloc_tests DISCOVERY_TIMEOUT 60)
