#pragma once
// SIGINT and SIGTERM as a flag: the handler only records the signal (nothing
// else is async-signal-safe), the service's loop polls stop_requested() and
// then shuts its DdsNode down, so no reader or writer is left undeleted.

namespace gp::transport {

// What a second SIGINT/SIGTERM does while a stop is pending.
enum class SecondSignal {
  kDefaultAction,  // dies the default way, so a stuck process still ends on a repeated Ctrl-C
  kCount,          // only counted (stop_signal_count): the caller decides, e.g. a launcher
};

// Installs the handlers (idempotent).
void install_stop_signals(SecondSignal second = SecondSignal::kDefaultAction);
bool stop_requested();
int stop_signal();        // the first signal received, 0 if none
int stop_signal_count();  // signals received so far

}  // namespace gp::transport
