// SIGINT and SIGTERM as a request to stop (SPEC.md: exit 130/143, what was computed
// written with "interrupted": true). The handler only records the signal; long work polls
// it at safe points (the simulation at each control tick, a log read between blocks) and
// stops there, so that no output is left half-written. A second signal of either kind
// ends the process at once (the default action), for a user who will not wait.
#pragma once

#include <stdexcept>
#include <string>

namespace pivotal {

/// Installs the handlers (once per process; the command-line layer calls it).
void install_interrupt_handlers();
/// The signal received (SIGINT, SIGTERM), or 0.
int interrupt_signal();
inline bool interrupted() { return interrupt_signal() != 0; }
/// 128 + the signal: 130 for SIGINT, 143 for SIGTERM.
int interrupt_exit_code();
/// "SIGINT" or "SIGTERM".
std::string interrupt_signal_name();

/// Thrown at a safe point when a signal came in: work with no partial result to keep.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& where);
};
void throw_if_interrupted(const char* where);

}  // namespace pivotal
