add_library(avoidlab_common status.cc fields.cc)
add_library(avoidlab::common ALIAS avoidlab_common)
target_include_directories(avoidlab_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(avoidlab_common PUBLIC fmt::fmt PRIVATE avoidlab_warnings)
