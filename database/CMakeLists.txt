# The study database (docs/outputs.md, The study database): SQLite, used
# only here (sqlite.h is the one file that sees sqlite3.h).
add_library(avoidlab_database sqlite.cc study_database.cc study_import.cc
                              study_diff.cc)
add_library(avoidlab::database ALIAS avoidlab_database)
target_link_libraries(avoidlab_database
  PUBLIC avoidlab::comparison avoidlab::tuning avoidlab::study
  PRIVATE SQLite::SQLite3 fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
