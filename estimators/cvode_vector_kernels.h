#pragma once

// Replacement kernels for the serial N_Vector that CVODE integrates the
// joint (x, P) system in (estimator.cvode.fast_vector_kernels, on by
// default). Private to the estimators library: only cvode_propagator.cc
// uses it.

#include <sundials/sundials_nvector.h>

namespace avoidlab {

// Replaces the kernels in the ops table of the serial vector v by the
// loops of cvode_vector_kernels.cc; clones of v inherit them.
void UseFastVectorKernels(N_Vector v);

}  // namespace avoidlab
