# The Python package `avoidlab` (docs/python.md): the pybind11 module
# _avoidlab and the pure-Python API around it, importable from
# build/<preset>/python and installed into the prefix's Python path.
# NO_EXTRAS: no link-time optimisation (the libraries are built without).
pybind11_add_module(_avoidlab NO_EXTRAS module.cc config_bindings.cc
                    estimator_bindings.cc study_bindings.cc
                    python_estimator.cc python_failures.cc python_values.cc
                    interrupt.cc)
target_link_libraries(_avoidlab PRIVATE avoidlab::cli
                      $<BUILD_INTERFACE:avoidlab_warnings>)
# avoidlab.testing.check_estimator runs the run-time conformance checks.
if(TARGET avoidlab_testing)
  target_link_libraries(_avoidlab PRIVATE avoidlab::testing)
  target_compile_definitions(_avoidlab PRIVATE AVOIDLAB_WITH_CONFORMANCE)
endif()
set(_avoidlab_python_dir ${PROJECT_BINARY_DIR}/python/avoidlab)
set_target_properties(_avoidlab PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                           ${_avoidlab_python_dir})
file(GLOB _avoidlab_python_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/avoidlab/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/avoidlab/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/avoidlab/py.typed)
file(MAKE_DIRECTORY ${_avoidlab_python_dir})
foreach(source IN LISTS _avoidlab_python_sources)
  get_filename_component(name ${source} NAME)
  if(NOT EXISTS ${_avoidlab_python_dir}/${name})
    file(CREATE_LINK ${source} ${_avoidlab_python_dir}/${name} SYMBOLIC)
  endif()
endforeach()
set(AVOIDLAB_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the avoidlab package, below the prefix")
install(TARGETS _avoidlab DESTINATION ${AVOIDLAB_PYTHON_INSTALL_DIR}/avoidlab
        COMPONENT python)
install(FILES ${_avoidlab_python_sources}
        DESTINATION ${AVOIDLAB_PYTHON_INSTALL_DIR}/avoidlab COMPONENT python)
