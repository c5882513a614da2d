# Google Benchmark suite: one binary, `--benchmark_format=json` works.
#   (a) propagators x settings, (b) spherical EKF predict + update per
#   propagator, (c) guidance step, (d) closed-loop episode and Monte Carlo
#   throughput, (e) the particle filter's floors.
add_executable(avoidlab_benchmarks
  benchmark_scenarios.cc propagator_benchmark.cc estimator_benchmark.cc
  closed_loop_benchmark.cc)
target_include_directories(avoidlab_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(avoidlab_benchmarks PRIVATE avoidlab::study fmt::fmt
                      benchmark::benchmark_main avoidlab_warnings)
