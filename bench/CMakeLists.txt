find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flexmbd_bench ${BENCH_SOURCES})
target_link_libraries(flexmbd_bench PRIVATE flexmbd_core benchmark::benchmark)
target_compile_definitions(flexmbd_bench PRIVATE FLEXMBD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# WebSocket streaming throughput of `flexmbd serve` (frames/s to 1..K clients, bytes per
# frame, replay and live): a plain executable, not Google Benchmark. Only server headers and
# websocketpp here (no Eigen after Asio: glibc's resolv.h macros break it).
add_executable(flexmbd_stream_bench ${CMAKE_CURRENT_SOURCE_DIR}/stream/stream_bench.cpp)
target_link_libraries(flexmbd_stream_bench PRIVATE flexmbd_server nlohmann_json::nlohmann_json
                      Threads::Threads)
target_compile_definitions(flexmbd_stream_bench PRIVATE FLEXMBD_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_compile_options(flexmbd_stream_bench PRIVATE -Wall -Wextra)
