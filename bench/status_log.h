#pragma once
// A learner's metrics.jsonl read back as Status messages, for the benchmarks
// that start a learner and report how its run went. (Plots read the same
// files as plain rows: cli/training_log.h.)

#include <string>
#include <vector>

#include "wire.pb.h"

namespace gp::bench {

// Every line that parses as a Status (unknown fields ignored), in file order;
// other lines are skipped. Throws std::runtime_error naming the file when
// none does.
std::vector<graphprox::proto::Status> read_status_log(const std::string& path);

}  // namespace gp::bench
