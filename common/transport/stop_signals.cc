#include "transport/stop_signals.h"

#include <signal.h>

#include <csignal>

namespace gp::transport {
namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_count = 0;
volatile std::sig_atomic_t g_second_kills = 1;

extern "C" void on_stop_signal(int sig) {
  if (g_count < 1000) g_count = g_count + 1;
  if (g_signal != 0) {
    if (g_second_kills) {  // die the default way
      signal(sig, SIG_DFL);
      raise(sig);
    }
    return;
  }
  g_signal = sig;
}

}  // namespace

void install_stop_signals(SecondSignal second) {
  g_second_kills = second == SecondSignal::kDefaultAction ? 1 : 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking call returns EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() { return g_signal != 0; }
int stop_signal() { return g_signal; }
int stop_signal_count() { return g_count; }

}  // namespace gp::transport
