# Method comparison studies (`avoidlab compare`): variants of a base config on
# common random numbers, paired statistics, the report.
add_library(avoidlab_comparison compare_plan.cc
  compare_study.cc compare_report.cc compare_tables.cc compare_daa.cc
  tune_variants.cc
  comparison.cc declared_tables.cc)
add_library(avoidlab::comparison ALIAS avoidlab_comparison)
target_link_libraries(avoidlab_comparison
  PUBLIC avoidlab::study avoidlab::stats avoidlab::tuning
         nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus Boost::headers fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
