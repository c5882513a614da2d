# The association math: the optimal assignment against hand-worked cases and
# brute force, the PDA weights against a hand-computed step and their
# limits, the OSPA distance's hand cases and metric properties.
avoidlab_test(test_association SOURCES association_math_test.cc
              LIBS avoidlab::association)
