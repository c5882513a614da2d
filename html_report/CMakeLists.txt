# The HTML report (docs/report.md): one self-contained page per study, its
# script, style and the vendored charting library embedded in the program.
set(_chartjs ${PROJECT_SOURCE_DIR}/third_party/chartjs/chart.umd.min.js)
set(_chartjs_sha256
    aa7281a46b2bee72d57d87f710ff7d4e085b6c44681b0eb79556dd2513c96ea8)
file(SHA256 ${_chartjs} _chartjs_actual)
if(NOT _chartjs_actual STREQUAL _chartjs_sha256)
  message(FATAL_ERROR "${_chartjs}: sha256 ${_chartjs_actual}, expected "
          "${_chartjs_sha256} (third_party/chartjs/README.md says how to "
          "update it)")
endif()
set(_assets ${_chartjs} ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js
            ${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css)
set(_embedded ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc)
add_custom_command(
  OUTPUT ${_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_embedded}
          "-DNAMES=kChartJs\\;kReportJs\\;kReportCss"
          "-DFILES=${_chartjs}\\;${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js\\;${CMAKE_CURRENT_SOURCE_DIR}/assets/report.css"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${_assets} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the HTML report's assets")
add_library(avoidlab_html_report html_report.cc ${_embedded})
set_source_files_properties(${_embedded} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_library(avoidlab::html_report ALIAS avoidlab_html_report)
target_link_libraries(avoidlab_html_report
  PUBLIC avoidlab::database
  PRIVATE fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
