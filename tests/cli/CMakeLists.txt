# The strict flag-value parser of the command line (cli/), built here so
# it runs without the program (the sanitizer presets build no command line).
avoidlab_test(test_flag_parsing
  SOURCES flag_parsing_test.cc ${PROJECT_SOURCE_DIR}/cli/flag_parsing.cc
  LIBS avoidlab::common)
