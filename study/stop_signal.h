#pragma once

// Ctrl-C (SIGINT) and SIGTERM stop a long command cleanly: the first signal
// only raises a flag, which the Monte Carlo workers and the tuning search
// read before they start new work; the runs in flight finish, the command
// writes what it has, marked interrupted, and exits 128 + the signal (130,
// 143). A second SIGINT or SIGTERM ends the process at once with that
// status (nothing more is written; runs.partial.csv keeps whole rows).

namespace avoidlab {

// Installs the handlers (idempotent). `command` names the process in the
// message printed on the first signal.
void InstallStopHandlers(const char* command);

// 0 until a stop signal arrived, then SIGINT or SIGTERM.
int StopSignal();
inline bool StopRequested() { return StopSignal() != 0; }

// 128 + the signal: the exit status of an interrupted command.
int StopExitStatus();

// Tests: behave as if `signal` had arrived (0 clears).
void SetStopSignalForTesting(int signal);

}  // namespace avoidlab
