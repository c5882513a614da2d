#pragma once

// The tracebacks of Python estimators that raised. A raising method fails
// its run with a one-line reason ("my_filter.update raised RuntimeError:
// ..."); the whole traceback is recorded here, keyed by the track, and the
// package puts it into the study's tracebacks.txt.

#include <string>
#include <vector>

#include "avoidlab/estimators/estimator_options.h"

namespace avoidlab::python {

struct PythonFailure {
  std::string where;  // "my_filter.update"
  EstimatorRandomKey track;
  std::string traceback;  // as Python's traceback module formats it
};

// Thread-safe.
void RecordPythonFailure(PythonFailure failure);
// The failures recorded since the last call, in the order recorded.
std::vector<PythonFailure> TakePythonFailures();
// tracebacks.txt: one block per failure, or empty when there is none.
std::string PythonFailuresText(const std::vector<PythonFailure>& failures);

}  // namespace avoidlab::python
