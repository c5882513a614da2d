# Google Benchmark suite: one binary, `--benchmark_format=json` works.
add_executable(avoidlab_benchmarks estimator_benchmark.cc)
target_link_libraries(avoidlab_benchmarks PRIVATE avoidlab::sim
                      benchmark::benchmark_main avoidlab_warnings)
