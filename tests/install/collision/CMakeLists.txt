# A program that registers an estimator the registry must refuse
# (tests/install/install_test.sh): a taken name, or a section named like a
# shared key of [estimator], chosen by $AVOIDLAB_COLLISION.
cmake_minimum_required(VERSION 3.25)
project(avoidlab_collision LANGUAGES CXX)
find_package(avoidlab 0.1 REQUIRED)
add_executable(collision collision.cc)
target_link_libraries(collision PRIVATE avoidlab::cli)
