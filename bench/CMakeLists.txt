# Benchmarks (Google Benchmark), not tests: build with -DSHEARDEM_ENABLE_BENCHMARK=ON and run
# e.g. `bench/bench_spectrum --benchmark_counters_tabular=true`.
add_executable(bench_spectrum bench_spectrum.cpp)
target_link_libraries(bench_spectrum PRIVATE sheardem_core benchmark::benchmark sheardem_warnings)
set_target_properties(bench_spectrum PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE sheardem_core benchmark::benchmark sheardem_warnings)
set_target_properties(bench_step PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
