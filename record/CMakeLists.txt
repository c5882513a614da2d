# The run record declared once, and what is made from the declaration:
# runs.csv and timing.csv, the binary codec, the column table, the values
# summary.json describes.
add_library(avoidlab_record record_visitor.cc run_record.cc runs_csv.cc
                            record_codec.cc column_table.cc column_values.cc
                            table.cc markdown_table.cc)
add_library(avoidlab::record ALIAS avoidlab_record)
target_link_libraries(avoidlab_record PUBLIC avoidlab::common nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
