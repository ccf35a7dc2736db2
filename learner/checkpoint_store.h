#pragma once
// The learner's checkpoints: <run dir>/checkpoints/checkpoint-<version>.pb,
// each written atomically (util/atomic_file.h: temp file, fsync, rename), the
// newest `keep` kept. A crash mid-write leaves at most a stray temp file
// (removed when the next store opens the folder), never a broken checkpoint
// under a final name; newest() also skips any file that does not parse, so
// resume always finds the last good one.

#include <optional>
#include <string>
#include <vector>

#include "checkpoint.pb.h"

namespace gp {

class CheckpointStore {
 public:
  // Creates the folder. Throws std::runtime_error naming it when it cannot.
  CheckpointStore(const std::string& run_dir, int keep);

  // Writes and prunes; returns the path written.
  std::string save(const graphprox::proto::Checkpoint& checkpoint);
  // The newest checkpoint that parses, with its path; nothing when none.
  std::optional<std::pair<std::string, graphprox::proto::Checkpoint>> newest() const;
  // Final checkpoint names, oldest first.
  std::vector<std::string> list() const;

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  int keep_;
};

}  // namespace gp
