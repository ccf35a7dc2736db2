#pragma once
// A learner's run folder, apart from its checkpoints (learner/checkpoint_store.h):
//   config.textproto   the config of the latest start (a differing earlier
//                      one is kept as config.textproto.previous)
//   dds.json           run id, DDS domain, partition and learner, so that
//                      `graphprox monitor --run-dir` finds the run
//   init_policy.json   the policy a run started from (--init-policy), kept
//                      so summary.json names it after any number of resumes
//   metrics.jsonl      one Status per line, appended
//   summary.json       what the run trained and where, written at its end
//                      for `graphprox package` and the results page
// Files other than metrics.jsonl are written atomically (util/atomic_file.h).

#include <cstdint>
#include <fstream>
#include <map>
#include <string>

#include "wire.pb.h"

namespace gp {

// summary.json's content besides the final status.
struct RunSummary {
  std::string config_path;
  std::string model;  // the model kind's name
  std::string end;    // why the run ended
  int robots = 0;     // per episode; 0 when it varies (training floors)
  std::map<uint32_t, uint64_t> chunks_received_by_actor;  // since this process started
};

// The JSON of init_policy.json for a run starting from the policy file at
// `path` with weights `version`: with the training that made it when a
// packaged summary.json sits beside it. Throws InputError for a bad summary.
std::string describe_init_policy(const std::string& path, uint64_t version);

class RunDir {
 public:
  // Creates the folder; throws InputError when it cannot.
  explicit RunDir(std::string dir);

  const std::string& path() const { return dir_; }
  std::string file(const std::string& name) const;

  void keep_config_copy(const std::string& config_path) const;
  void write_dds_file(const std::string& run_id, uint32_t domain_id, const std::string& partition,
                      const graphprox::proto::LearnerIdentity& learner) const;
  void write_init_policy(const std::string& json) const;
  // Opens metrics.jsonl for appending; throws InputError when it cannot.
  void open_metrics();
  void append_metrics(const graphprox::proto::Status& status);
  // `final_status` is the run's last Status; init_policy.json, when there,
  // is named in it (left out, with an error logged, when it does not read).
  void write_summary(const graphprox::proto::Status& final_status, const RunSummary& summary) const;

 private:
  std::string dir_;
  std::ofstream metrics_;
};

}  // namespace gp
