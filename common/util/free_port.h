#pragma once
// A TCP port free on 127.0.0.1 now, for a rendezvous this host serves (the
// learner ranks' store): bound to port 0, read back, released. Another
// process may take it before it is used; the store then fails to listen
// and says so.

#include <cstdint>

namespace gp {

// Throws std::runtime_error when no socket can be bound.
uint16_t free_loopback_port();

}  // namespace gp
