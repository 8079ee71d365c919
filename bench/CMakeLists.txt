# Google Benchmark kernels of the DEM engine (not tests: speed goes here and in docs/performance.md).
add_executable(rockdem_bench_kernels bench_kernels.cpp)
target_link_libraries(rockdem_bench_kernels PRIVATE rockdem_core benchmark::benchmark)
rockdem_target_defaults(rockdem_bench_kernels)
set_target_properties(rockdem_bench_kernels PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
