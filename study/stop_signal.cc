#include "avoidlab/study/stop_signal.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace avoidlab {
namespace {

std::atomic<int> g_signal{0};
const char* g_command = "avoidlab";
static_assert(std::atomic<int>::is_always_lock_free,
              "the signal handler needs a lock-free flag");

void WriteStderr(const char* text) {
  [[maybe_unused]] const auto n = write(STDERR_FILENO, text, std::strlen(text));
}

extern "C" void OnStopSignal(int signal) {
  const int saved_errno = errno;
  int expected = 0;
  if (!g_signal.compare_exchange_strong(expected, signal)) {
    // The second signal: leave now, as the message promised.
    WriteStderr("\navoidlab: stopped at once\n");
    _exit(128 + signal);
  }
  WriteStderr("\n");
  WriteStderr(g_command);
  WriteStderr(signal == SIGTERM
                  ? ": SIGTERM: stopping after the runs in flight\n"
                  : ": interrupted: stopping after the runs in flight (Ctrl-C "
                    "again to stop at once)\n");
  errno = saved_errno;
}

}  // namespace

void InstallStopHandlers(const char* command) {
  g_command = command;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int StopSignal() { return g_signal.load(std::memory_order_relaxed); }

int StopExitStatus() { return 128 + StopSignal(); }

void SetStopSignalForTesting(int signal) { g_signal.store(signal); }

}  // namespace avoidlab
