# The strict flag-value parser of the command line (apps/), built here so
# it runs without the apps (the sanitizer preset builds no apps).
avoidlab_test(test_flag_parsing
  SOURCES flag_parsing_test.cc ${PROJECT_SOURCE_DIR}/apps/flag_parsing.cc
  LIBS avoidlab::common)
