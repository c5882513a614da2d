# cmake --install BUILD --prefix P: the public headers (include/avoidlab),
# the libraries and their CMake package (lib/cmake/avoidlab, relocatable),
# the avoidlab program, the plot scripts and the paper's configs
# (share/avoidlab). docs/development.md, Installing.
include(CMakePackageConfigHelpers)
include(${PROJECT_SOURCE_DIR}/cmake/public_headers.cmake)

foreach(header IN LISTS AVOIDLAB_PUBLIC_HEADERS)
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/avoidlab/${dir}
          COMPONENT dev)
endforeach()

# avoidlab::avoidlab: every layer.
add_library(avoidlab_all INTERFACE)
target_link_libraries(avoidlab_all INTERFACE avoidlab_cli)
set(_avoidlab_layers common plant estimators guidance association config record stats
                     episode metrics study tuning comparison database
                     html_report cli)
if(TARGET avoidlab_mpi)
  list(APPEND _avoidlab_layers mpi)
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
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(EXPORT avoidlabTargets NAMESPACE avoidlab::
        DESTINATION ${_avoidlab_cmake_dir} COMPONENT dev)
if(TARGET avoidlab_testing)
  set_target_properties(avoidlab_testing PROPERTIES EXPORT_NAME testing)
  install(TARGETS avoidlab_testing EXPORT avoidlabTestingTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  install(EXPORT avoidlabTestingTargets NAMESPACE avoidlab::
          DESTINATION ${_avoidlab_cmake_dir} COMPONENT dev)
endif()
install(TARGETS avoidlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        COMPONENT runtime)

# The optimised SUNDIALS (static, from .deps/) goes with the libraries that
# were built with it, in a folder of its own.
set(AVOIDLAB_BUNDLED_SUNDIALS "")
if(SUNDIALS_DIR MATCHES "/\\.deps/")
  get_filename_component(_sundials_root "${SUNDIALS_DIR}/../../.." ABSOLUTE)
  get_filename_component(_sundials_name "${_sundials_root}" NAME)
  set(_sundials_dest ${CMAKE_INSTALL_LIBDIR}/avoidlab/${_sundials_name})
  install(DIRECTORY ${_sundials_root}/include ${_sundials_root}/lib
          DESTINATION ${_sundials_dest} COMPONENT dev)
  set(AVOIDLAB_BUNDLED_SUNDIALS ${_sundials_dest}/lib/cmake/sundials)
endif()

set(AVOIDLAB_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/avoidlab)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/plots
        DESTINATION ${AVOIDLAB_INSTALL_DATADIR} COMPONENT runtime
        USE_SOURCE_PERMISSIONS FILES_MATCHING PATTERN "*.py")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/paper
                  ${PROJECT_SOURCE_DIR}/experiments/studies
        DESTINATION ${AVOIDLAB_INSTALL_DATADIR} COMPONENT runtime)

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
              ${PROJECT_SOURCE_DIR}/cmake/avoidlab_package_data.cc
        DESTINATION ${_avoidlab_cmake_dir} COMPONENT dev)

# Debian packages of the install (`cpack -G DEB` in the build directory;
# docs/development.md, Installing): avoidlab (the program, its plot scripts and the
# paper's configs; run-time libraries found by dpkg-shlibdeps),
# avoidlab-dev (headers, libraries, the CMake package; the Debian -dev
# packages its find_dependency calls need) and, when the Python package is
# built, python3-avoidlab (the package in /usr/lib/python3/dist-packages,
# for the python3 it was built against).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME avoidlab)
set(CPACK_PACKAGE_VENDOR avoidlab)
set(CPACK_PACKAGE_CONTACT "avoidlab maintainers <avoidlab@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Estimators and collision-cone guidance for vision-based UAV collision avoidance")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
if(TARGET _avoidlab)
  list(APPEND CPACK_COMPONENTS_ALL python)
  math(EXPR _avoidlab_python_next_minor "${Python_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-avoidlab)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
  # The module is built for one CPython (its file name says which); the
  # plot scripts of `write(dir, plots=True)` are in avoidlab.
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
      "avoidlab (= ${PROJECT_VERSION}), python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${_avoidlab_python_next_minor}), python3-numpy, python3-pandas")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_RECOMMENDS "python3-tqdm, python3-matplotlib")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SUGGESTS "python3-optuna")
  set(CPACK_COMPONENT_PYTHON_DESCRIPTION
      "The avoidlab Python package: configs, studies and estimators written in Python")
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME avoidlab)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-matplotlib")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME avoidlab-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(_avoidlab_dev_depends
    "avoidlab (= ${PROJECT_VERSION})" libeigen3-dev libfmt-dev
    libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libceres-dev
    libnlopt-dev libboost-dev libsqlite3-dev)
if(NOT AVOIDLAB_BUNDLED_SUNDIALS)
  list(APPEND _avoidlab_dev_depends libsundials-dev)
endif()
if(AVOIDLAB_MPI)
  list(APPEND _avoidlab_dev_depends libopenmpi-dev)
endif()
list(JOIN _avoidlab_dev_depends ", " CPACK_DEBIAN_DEV_PACKAGE_DEPENDS)
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "libgtest-dev")
include(CPack)
