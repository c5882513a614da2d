# An estimator from outside avoidlab: a standalone project against the
# installed package (no path into avoidlab's source tree).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<avoidlab prefix>
#   cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.25)
project(avoidlab_pseudo_linear LANGUAGES CXX)

# No C++ standard to set and no data directory to pass: the package's
# targets carry C++20, and its config tells the command line where the
# plot scripts are.
find_package(avoidlab 0.1 REQUIRED)

add_library(pseudo_linear pseudo_linear_estimator.cc
                          pseudo_linear_registration.cc)
target_link_libraries(pseudo_linear PUBLIC avoidlab::estimators)
target_compile_options(pseudo_linear PRIVATE -Wall -Wextra -Wpedantic)

# The command line with the estimator registered: every avoidlab command.
add_executable(avoidlab-pl main.cc)
target_link_libraries(avoidlab-pl PRIVATE pseudo_linear avoidlab::cli)

# avoidlab's conformance suite on it (needs GoogleTest: avoidlab::testing).
if(TARGET avoidlab::testing)
  enable_testing()
  include(GoogleTest)
  add_executable(pseudo_linear_conformance conformance_test.cc)
  target_link_libraries(pseudo_linear_conformance PRIVATE pseudo_linear
                        avoidlab::testing GTest::gtest_main)
  gtest_discover_tests(pseudo_linear_conformance)
endif()
