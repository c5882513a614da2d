# Monte Carlo (bit-identical on any thread count), summaries, the paper's
# studies, faults inside one run.
avoidlab_test(test_study
  SOURCES monte_carlo_test.cc summary_test.cc paper_configs_test.cc
          fault_injection_test.cc
  LIBS avoidlab::study)
target_compile_definitions(test_study PRIVATE
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
