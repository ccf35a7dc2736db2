#pragma once
// The fixture of tests that start real GraphProx processes over real DDS on
// loopback: a temporary folder, a DDS domain and a run id of this test
// process's own (ctest runs test processes in parallel), a small run config
// and a bounded way to run a program to its end.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "test_ids.h"
#include "test_support.h"
#include "util/child_process.h"

namespace gp::test {

const std::string kBin = GRAPHPROX_BIN_DIR;

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

class DdsRunTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    domain_ = test_domain();
    run_id_ = test_run_id("e2e");
    env_ = {"GRAPHPROX_DDS_DOMAIN=" + std::to_string(domain_)};
  }

  // A 16x12 warehouse with 4 robots, 2 envs per actor and 16-step chunks;
  // `ppo` goes into the ppo section, `more` after it.
  std::string small_config_text(const std::string& ppo, const std::string& more = "") const {
    return "run_id: \"" + run_id_ +
           "\"\n"
           "map { warehouse { width: 16 height: 12 } }\n"
           "robots: 4\n"
           "sim { max_steps: 48 }\n"
           "actor { envs: 2 chunk_steps: 16 }\n"
           "ppo { " +
           ppo + " }\n" + more;
  }
  // The same with PPO updates of 4 chunks and `budget` environment steps.
  std::string config_text(uint64_t budget) const {
    return small_config_text("batch_chunks: 4 epochs: 2 minibatches: 2 env_step_budget: " +
                             std::to_string(budget));
  }
  std::string config(uint64_t budget) {
    return write("run" + std::to_string(budget) + ".textproto", config_text(budget));
  }

  // Runs a program to completion (bounded), returning its exit and output.
  std::pair<ChildExit, std::string> run(
      const std::vector<std::string>& argv,
      std::chrono::milliseconds limit = std::chrono::milliseconds(240000)) {
    return run(argv, env_, limit);
  }
  // The same with `env` instead of the test's environment.
  std::pair<ChildExit, std::string> run(const std::vector<std::string>& argv,
                                        const std::vector<std::string>& env,
                                        std::chrono::milliseconds limit) {
    const std::string log = path("out-" + std::to_string(runs_++) + ".log");
    ChildProcess p(argv, {env, log});
    auto e = p.wait_for(limit);
    const ChildExit end = e ? *e : p.stop(std::chrono::milliseconds(2000));
    if (!e) ADD_FAILURE() << argv[0] << " did not finish in time";
    return {end, slurp(log)};
  }

  uint32_t domain_ = 0;
  std::string run_id_;
  std::vector<std::string> env_;
  int runs_ = 0;
};

}  // namespace gp::test
