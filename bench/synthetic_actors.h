#pragma once
// The parent's side of the synthetic actors (chunk_publisher.h): publisher
// processes started as copies of this executable (`bench <command>
// --publish ...`), and the "sent N" counts they report when done.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "bench/chunk_publisher.h"
#include "util/child_process.h"

namespace gp::bench {

class SyntheticActors {
 public:
  // Starts one publisher of `bench <command>` with `p` (its time as
  // `seconds_flag`); its stderr goes to `log_file` when set.
  void start(const std::string& command, const std::string& seconds_flag, const PublisherArgs& p,
             const std::string& log_file = "");
  // Reads the counts that have arrived; throws std::runtime_error for a
  // publisher that ended without one.
  void poll();
  bool all_reported() const { return reports_ == publishers_.size(); }
  uint64_t sent() const { return sent_; }
  // Stops every publisher (SIGTERM) and waits up to `timeout` for each; call
  // it once the reader has taken what they sent.
  void stop(std::chrono::milliseconds timeout);

 private:
  struct Publisher {
    ChildProcess process;
    uint32_t actor_id = 0;
    bool reported = false;
  };
  std::vector<Publisher> publishers_;
  size_t reports_ = 0;
  uint64_t sent_ = 0;
};

}  // namespace gp::bench
