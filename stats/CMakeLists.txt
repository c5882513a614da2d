# The statistics tuning and comparison share: Wilson intervals, sample
# distributions, the exact McNemar test, Newcombe's paired interval and
# Holm's correction, the paired t-test, chi-square consistency bands.
add_library(avoidlab_stats wilson.cc distribution.cc mcnemar.cc
                           paired_statistics.cc paired_t.cc
                           chi_square_band.cc)
add_library(avoidlab::stats ALIAS avoidlab_stats)
target_link_libraries(avoidlab_stats PUBLIC avoidlab::common
                      PRIVATE Boost::headers $<BUILD_INTERFACE:avoidlab_warnings>)
