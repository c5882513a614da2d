# The run record's declaration and what is made from it: runs.csv written
# and read back, the binary codec, timing.csv.
avoidlab_test(test_record
  SOURCES runs_csv_test.cc record_codec_test.cc
  LIBS avoidlab::record)
