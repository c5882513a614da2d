avoidlab_test(test_database
  SOURCES study_database_test.cc study_diff_test.cc
  LIBS avoidlab::database)
