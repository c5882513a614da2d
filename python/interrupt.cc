#include "avoidlab/python/interrupt.h"

#include <atomic>

namespace avoidlab::python {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

}  // namespace

ScopedInterruptHandler::ScopedInterruptHandler() {
  g_interrupted.store(false);
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &previous_);
}

ScopedInterruptHandler::~ScopedInterruptHandler() {
  sigaction(SIGINT, &previous_, nullptr);
}

bool InterruptRequested() { return g_interrupted.load(); }

}  // namespace avoidlab::python
