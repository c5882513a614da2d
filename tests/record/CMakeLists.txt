# The run record's declaration and what is made from it: runs.csv written
# and read back, the binary codec, timing.csv, the success bands.
avoidlab_test(test_record
  SOURCES runs_csv_test.cc record_codec_test.cc success_bands_test.cc
  LIBS avoidlab::record)
