# avoidlab::testing: the estimator conformance suite for plug-in authors
# (estimator_conformance.h, a GoogleTest typed suite), the flight it uses,
# and the central-difference Jacobian every Jacobian test calls.
add_library(avoidlab_testing conformance_flight.cc runtime_conformance.cc)
add_library(avoidlab::testing ALIAS avoidlab_testing)
target_link_libraries(avoidlab_testing PUBLIC avoidlab::estimators GTest::gtest
                      PRIVATE fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
