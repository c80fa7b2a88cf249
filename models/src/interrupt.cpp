#include "pivotal/models/interrupt.h"

#include <signal.h>

#include <csignal>

namespace pivotal {

namespace {
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  if (g_signal != 0) {  // the second: stop now
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    return;
  }
  g_signal = sig;
}
}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocked read (a FIFO) returns and the command stops
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() { return static_cast<int>(g_signal); }
int interrupt_exit_code() { return 128 + interrupt_signal(); }
std::string interrupt_signal_name() {
  return interrupt_signal() == SIGINT ? "SIGINT" : interrupt_signal() == SIGTERM ? "SIGTERM" : "a signal";
}

Interrupted::Interrupted(const std::string& where) : std::runtime_error("interrupted by " + interrupt_signal_name() + " " + where) {}

void throw_if_interrupted(const char* where) {
  if (interrupted()) throw Interrupted(where);
}

}  // namespace pivotal
