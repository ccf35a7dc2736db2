#pragma once
// What learner ranks tell each other besides gradients, over the ranks'
// store (LearnerRanks::put/get/take):
//   start        rank 0's starting state (a checkpoint: fresh, from a
//                policy, or resumed) that every other rank takes as its own,
//                so all ranks begin with the same parameters and optimiser.
//   after_update every rank but 0 reports what it received, trained and
//                dropped since its last report and the episodes its chunks
//                finished and the policy lags of its chunks (proto
//                RankReport); rank 0 adds them to its episode window, its
//                lag counts and to the counts of its status, its
//                checkpoints and its summary. So rank 0 alone speaks for the
//                run: received = trained + dropped holds over all ranks.
//   finish       the same once more after the queues closed.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "checkpoint.pb.h"
#include "learner/chunk_ingest.h"
#include "learner/learner_ranks.h"
#include "learner/training_loop.h"
#include "wire.pb.h"

namespace gp {

class RankExchange {
 public:
  RankExchange(LearnerRanks& ranks, graphprox::proto::LearnerIdentity self)
      : ranks_(ranks), self_(std::move(self)) {}

  // Rank 0 offers `start`; the others load it into `loop`. Then each rank
  // counts its reports from what `loop` and `ingest` hold now, and rank 0
  // hears from every other rank once.
  void share_start(const graphprox::proto::Checkpoint& start, TrainingLoop& loop,
                   const ChunkIngest& ingest);
  // After every update, on every rank; `update` numbers it (the same on all ranks).
  void after_update(uint64_t update, TrainingLoop& loop, const ChunkIngest& ingest);
  void finish(TrainingLoop& loop, const ChunkIngest& ingest) { exchange("final", loop, ingest); }

  // Rank 0: the other ranks' counts added into a status (with the ranks'
  // list), a checkpoint, or the received-by-actor map of the summary.
  void add_to(graphprox::proto::Status& status, const TrainingLoop& loop,
              const ChunkIngest& ingest) const;
  void add_to(graphprox::proto::Checkpoint& checkpoint) const;
  void add_to(std::map<uint32_t, uint64_t>& received_by_actor) const;

 private:
  void exchange(const std::string& key, TrainingLoop& loop, const ChunkIngest& ingest);
  graphprox::proto::RankReport report(TrainingLoop& loop, const ChunkIngest& ingest);
  void merge(const graphprox::proto::RankReport& r, TrainingLoop& loop);

  LearnerRanks& ranks_;
  const graphprox::proto::LearnerIdentity self_;
  // This rank's totals at its last report.
  uint64_t sent_received_ = 0, sent_trained_ = 0;
  std::map<std::string, uint64_t> sent_dropped_;
  std::map<uint32_t, uint64_t> sent_by_actor_;
  std::vector<uint64_t> sent_lags_;
  // Rank 0: the other ranks' totals, by rank.
  std::map<uint32_t, graphprox::proto::LearnerRankState> others_;
  std::map<std::string, uint64_t> others_dropped_;
  std::map<uint32_t, uint64_t> others_by_actor_;
};

}  // namespace gp
