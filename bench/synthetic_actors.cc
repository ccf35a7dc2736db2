#include "bench/synthetic_actors.h"

#include <signal.h>

#include <stdexcept>

namespace gp::bench {

void SyntheticActors::start(const std::string& command, const std::string& seconds_flag,
                            const PublisherArgs& p, const std::string& log_file) {
  const std::vector<std::string> argv = {"/proc/self/exe", "bench",
                                         command,          "--publish",
                                         "--config",       p.config,
                                         "--chunks",       p.chunks_file,
                                         "--run-id",       p.run_id,
                                         "--domain",       std::to_string(p.domain_id),
                                         "--actor-id",     std::to_string(p.actor_id),
                                         seconds_flag,     std::to_string(p.seconds)};
  publishers_.push_back(
      {ChildProcess(argv, ChildOptions{{}, log_file, /*capture_stdout=*/true}), p.actor_id, false});
}

void SyntheticActors::poll() {
  for (Publisher& p : publishers_) {
    if (p.reported) continue;
    // A publisher that has exited may still have its last line in the pipe.
    const bool ended = !p.process.running();
    auto line = p.process.read_line(std::chrono::milliseconds(ended ? 1000 : 0));
    if (line && line->rfind("sent ", 0) == 0) {
      sent_ += std::stoull(line->substr(5));
      p.reported = true;
      ++reports_;
    } else if (!line && ended) {
      throw std::runtime_error("publisher " + std::to_string(p.actor_id) +
                               " ended without a count");
    }
  }
}

void SyntheticActors::stop(std::chrono::milliseconds timeout) {
  for (Publisher& p : publishers_)
    if (p.process.running()) p.process.signal(SIGTERM);
  for (Publisher& p : publishers_) p.process.wait_for(timeout);
}

}  // namespace gp::bench
