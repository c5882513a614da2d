avoidlab_test(test_stats
  SOURCES chi_square_band_test.cc mcnemar_test.cc paired_statistics_test.cc
          paired_t_test.cc
  LIBS avoidlab::stats)
