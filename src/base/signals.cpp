#include "base/signals.hpp"

#include <csignal>
#include <cstring>
#include <unistd.h>

namespace icepd {

namespace {
volatile std::sig_atomic_t g_stop = 0;

void on_signal(int sig) {
  if (g_stop) { // a second signal: stop at once, with the signal's default action
    std::signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  g_stop = sig;
}
} // namespace

void install_stop_signals() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof(sa));
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

int stop_signal() {
  return g_stop;
}

void request_stop(int sig) {
  g_stop = sig;
}

} // namespace icepd
