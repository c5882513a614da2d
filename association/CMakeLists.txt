# Data association math, pure functions on Eigen types: the optimal
# (Hungarian) track-to-detection assignment, the parametric PDA association
# probabilities, the OSPA distance between point sets; and the tracker's
# [association] options.
add_library(avoidlab_association optimal_assignment.cc pda_weights.cc ospa.cc
                                 jpda_weights.cc association_options.cc)
add_library(avoidlab::association ALIAS avoidlab_association)
# avoidlab::common carries the "avoidlab/..." include root and C++20 to
# every layer (common/CMakeLists.txt); plant links Eigen the same way.
target_link_libraries(avoidlab_association PUBLIC avoidlab::common Eigen3::Eigen
                      PRIVATE fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
