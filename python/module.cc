// avoidlab._avoidlab: the C++ side of the Python package. The documented
// API is the package (python/avoidlab/); the parts are in bindings.h.

#include <pybind11/pybind11.h>

#include "avoidlab/python/bindings.h"

PYBIND11_MODULE(_avoidlab, m) {
  m.doc() = "The C++ core of avoidlab; use the avoidlab package.";
  avoidlab::python::BindConfig(m);
  avoidlab::python::BindEstimators(m);
  avoidlab::python::BindStudies(m);
}
