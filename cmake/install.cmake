# cmake --install BUILD --prefix P: the public headers (include/avoidlab),
# the libraries and their CMake package (lib/cmake/avoidlab, relocatable),
# the avoidlab program, the plot scripts and the paper's configs
# (share/avoidlab). docs/development.md, Installing.
include(CMakePackageConfigHelpers)
include(${PROJECT_SOURCE_DIR}/cmake/public_headers.cmake)

foreach(header IN LISTS AVOIDLAB_PUBLIC_HEADERS)
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/avoidlab/${dir})
endforeach()

# avoidlab::avoidlab: every layer.
add_library(avoidlab_all INTERFACE)
target_link_libraries(avoidlab_all INTERFACE avoidlab_cli)
set(_avoidlab_layers common plant estimators guidance config record stats
                     episode metrics study tuning comparison cli)
if(TARGET avoidlab_cluster)
  list(APPEND _avoidlab_layers cluster)
endif()
set(_avoidlab_targets avoidlab_all)
foreach(layer IN LISTS _avoidlab_layers)
  set_target_properties(avoidlab_${layer} PROPERTIES EXPORT_NAME ${layer})
  list(APPEND _avoidlab_targets avoidlab_${layer})
endforeach()
set_target_properties(avoidlab_all PROPERTIES EXPORT_NAME avoidlab)
add_library(avoidlab::avoidlab ALIAS avoidlab_all)

set(_avoidlab_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/avoidlab)
install(TARGETS ${_avoidlab_targets} EXPORT avoidlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT avoidlabTargets NAMESPACE avoidlab::
        DESTINATION ${_avoidlab_cmake_dir})
if(TARGET avoidlab_testing)
  set_target_properties(avoidlab_testing PROPERTIES EXPORT_NAME testing)
  install(TARGETS avoidlab_testing EXPORT avoidlabTestingTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT avoidlabTestingTargets NAMESPACE avoidlab::
          DESTINATION ${_avoidlab_cmake_dir})
endif()
install(TARGETS avoidlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The optimised SUNDIALS (static, from .deps/) goes with the libraries that
# were built with it, in a folder of its own.
set(AVOIDLAB_BUNDLED_SUNDIALS "")
if(SUNDIALS_DIR MATCHES "/\\.deps/")
  get_filename_component(_sundials_root "${SUNDIALS_DIR}/../../.." ABSOLUTE)
  get_filename_component(_sundials_name "${_sundials_root}" NAME)
  set(_sundials_dest ${CMAKE_INSTALL_LIBDIR}/avoidlab/${_sundials_name})
  install(DIRECTORY ${_sundials_root}/include ${_sundials_root}/lib
          DESTINATION ${_sundials_dest})
  set(AVOIDLAB_BUNDLED_SUNDIALS ${_sundials_dest}/lib/cmake/sundials)
endif()

set(AVOIDLAB_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/avoidlab)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/plots
        DESTINATION ${AVOIDLAB_INSTALL_DATADIR}
        USE_SOURCE_PERMISSIONS FILES_MATCHING PATTERN "*.py")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/paper
                  ${PROJECT_SOURCE_DIR}/experiments/studies
        DESTINATION ${AVOIDLAB_INSTALL_DATADIR})

configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/avoidlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/avoidlabConfig.cmake
  INSTALL_DESTINATION ${_avoidlab_cmake_dir}
  PATH_VARS AVOIDLAB_INSTALL_DATADIR)
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/avoidlabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/avoidlabConfig.cmake
              ${PROJECT_BINARY_DIR}/avoidlabConfigVersion.cmake
        DESTINATION ${_avoidlab_cmake_dir})
