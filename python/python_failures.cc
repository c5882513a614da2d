#include "avoidlab/python/python_failures.h"

#include <fmt/format.h>

#include <mutex>

namespace avoidlab::python {
namespace {

std::mutex g_mutex;
std::vector<PythonFailure>& Failures() {
  static auto* failures = new std::vector<PythonFailure>;
  return *failures;
}

}  // namespace

void RecordPythonFailure(PythonFailure failure) {
  std::lock_guard<std::mutex> lock(g_mutex);
  Failures().push_back(std::move(failure));
}

std::vector<PythonFailure> TakePythonFailures() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<PythonFailure> taken;
  taken.swap(Failures());
  return taken;
}

std::string PythonFailuresText(const std::vector<PythonFailure>& failures) {
  std::string text;
  for (const PythonFailure& f : failures) {
    text += fmt::format(
        "{} raised in run {} (seed {}), track {} (obstacles first, then the "
        "destination):\n{}",
        f.where, f.track.run, f.track.seed, f.track.object, f.traceback);
    if (!text.empty() && text.back() != '\n') text += '\n';
    text += '\n';
  }
  return text;
}

}  // namespace avoidlab::python
