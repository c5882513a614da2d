# The run record's declaration and what is made from it: runs.csv written
# and read back, the binary codec, timing.csv, the documented column table,
# the success bands.
avoidlab_test(test_record
  SOURCES runs_csv_test.cc record_codec_test.cc column_table_test.cc
          success_bands_test.cc
  LIBS avoidlab::record)
target_compile_definitions(test_record PRIVATE
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
