cmake_minimum_required(VERSION 3.18)
project(flexmbd VERSION 0.1 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Debian packages only (see README.md; scripts/install-deps installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# SuiteSparse 5.12 (Debian libsuitesparse-dev): headers in /usr/include/suitesparse.
find_path(SUITESPARSE_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib klu umfpack cholmod amd colamd camd ccolamd btf suitesparseconfig)
  find_library(SS_${lib} ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SS_${lib}})
endforeach()

# Sanitizer builds (scripts/sanitize): every target of this project compiled and linked with
# -fsanitize=<list>, e.g. address,undefined or thread. Empty (the default) changes nothing.
set(FLEXMBD_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined | thread | empty")
if(FLEXMBD_SANITIZE)
  add_compile_options(-fsanitize=${FLEXMBD_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FLEXMBD_SANITIZE})
  if(FLEXMBD_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/*.cpp)
add_library(flexmbd_core STATIC ${CORE_SOURCES})
target_include_directories(flexmbd_core PUBLIC ${PROJECT_SOURCE_DIR}/core ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(flexmbd_core PUBLIC Eigen3::Eigen PkgConfig::MUPARSER ${SUITESPARSE_LIBRARIES}
                      Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(flexmbd_core PRIVATE -Wall -Wextra)

# server/: a library (the CLI, the models folder, REST, streaming, runs) that tests link
# too, and the flexmbd executable (main.cpp).
file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/server/*.cpp)
list(FILTER SERVER_SOURCES EXCLUDE REGEX "/main\\.cpp$")
# server/openapi.json, compiled in (GET /api/openapi.json serves it); an edit reconfigures.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/server/openapi.json)
file(READ ${PROJECT_SOURCE_DIR}/server/openapi.json FLEXMBD_OPENAPI_JSON)
configure_file(${PROJECT_SOURCE_DIR}/server/openapi_document.cpp.in
               ${PROJECT_BINARY_DIR}/generated/openapi_document.cpp @ONLY)
add_library(flexmbd_server STATIC ${SERVER_SOURCES} ${PROJECT_BINARY_DIR}/generated/openapi_document.cpp)
target_include_directories(flexmbd_server PUBLIC ${PROJECT_SOURCE_DIR}/server)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(flexmbd_server PUBLIC flexmbd_core PkgConfig::HTTPLIB
                      PRIVATE nlohmann_json::nlohmann_json)
# websocketpp 0.8.2 with Debian's standalone Asio (libasio-dev), C++17.
target_compile_definitions(flexmbd_server PUBLIC ASIO_STANDALONE)
target_compile_options(flexmbd_server PRIVATE -Wall -Wextra)
add_executable(flexmbd ${PROJECT_SOURCE_DIR}/server/main.cpp)
target_link_libraries(flexmbd PRIVATE flexmbd_server)
target_compile_options(flexmbd PRIVATE -Wall -Wextra)

option(FLEXMBD_TESTS "Build tests" ON)
if(FLEXMBD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(FLEXMBD_BENCH "Build benchmarks" ON)
if(FLEXMBD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer harnesses (fuzz/, docs/testing.md): clang only, a build folder of their own
# (scripts/fuzz).
option(FLEXMBD_FUZZ "Build the libFuzzer harnesses" OFF)
if(FLEXMBD_FUZZ)
  add_subdirectory(fuzz)
endif()
