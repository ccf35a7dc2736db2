#pragma once
// SIGINT and SIGTERM as a flag: the handler only records the signal (nothing
// else is async-signal-safe), the service's loop polls stop_requested() and
// then shuts its DdsNode down, so no reader or writer is left undeleted.

namespace gp::transport {

// Installs the handlers (idempotent). A second signal while a stop is
// pending takes the default action, so a stuck process still dies on a
// repeated Ctrl-C.
void install_stop_signals();
bool stop_requested();
int stop_signal();  // the signal received, 0 if none

}  // namespace gp::transport
