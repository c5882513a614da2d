#pragma once

// Ctrl-C while C++ runs with the GIL released (Python cannot take the
// signal then): the first SIGINT raises a flag that the study reads before
// each run starts, as the command line's Ctrl-C does; the caller then raises
// KeyboardInterrupt. Python's own handler is back when the scope ends.

#include <csignal>

namespace avoidlab::python {

class ScopedInterruptHandler {
 public:
  ScopedInterruptHandler();
  ~ScopedInterruptHandler();
  ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
  ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;

 private:
  struct sigaction previous_ {};
};

// A SIGINT arrived since the innermost handler was installed.
bool InterruptRequested();

}  // namespace avoidlab::python
