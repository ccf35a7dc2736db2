#include "learner/rank_exchange.h"

#include <stdexcept>

namespace gp {
namespace {

// `now - before` by key, the keys of `now` that grew.
template <class K>
std::map<K, uint64_t> growth(const std::map<K, uint64_t>& now,
                             const std::map<K, uint64_t>& before) {
  std::map<K, uint64_t> out;
  for (const auto& [k, v] : now) {
    const auto it = before.find(k);
    const uint64_t was = it == before.end() ? 0 : it->second;
    if (v > was) out[k] = v - was;
  }
  return out;
}

}  // namespace

void RankExchange::share_start(const graphprox::proto::Checkpoint& start, TrainingLoop& loop,
                               const ChunkIngest& ingest) {
  if (ranks_.rank() == 0) {
    ranks_.put("start", start.SerializeAsString());
  } else {
    graphprox::proto::Checkpoint c;
    if (!c.ParseFromString(ranks_.get("start")))
      throw std::runtime_error("learner rank " + std::to_string(ranks_.rank()) +
                               ": rank 0's starting state does not parse");
    loop.restore(c);
  }
  sent_received_ = ingest.received();
  sent_trained_ = loop.chunks_trained();
  sent_dropped_ = ingest.dropped();
  sent_by_actor_ = ingest.received_by_actor();
  sent_lags_ = loop.lag_chunks();
  exchange("hello", loop, ingest);  // rank 0 learns every rank's host and pid
}

graphprox::proto::RankReport RankExchange::report(TrainingLoop& loop, const ChunkIngest& ingest) {
  graphprox::proto::RankReport r;
  r.set_rank(static_cast<uint32_t>(ranks_.rank()));
  r.set_host(self_.host());
  r.set_pid(self_.pid());
  const uint64_t received = ingest.received(), trained = loop.chunks_trained();
  r.set_chunks_received(received - sent_received_);
  r.set_chunks_trained(trained - sent_trained_);
  sent_received_ = received;
  sent_trained_ = trained;
  std::map<std::string, uint64_t> dropped = ingest.dropped();
  loop.add_drops_to(dropped);
  for (const auto& [k, v] : growth(dropped, sent_dropped_)) (*r.mutable_dropped())[k] = v;
  sent_dropped_ = std::move(dropped);
  std::map<uint32_t, uint64_t> by_actor = ingest.received_by_actor();
  for (const auto& [k, v] : growth(by_actor, sent_by_actor_))
    (*r.mutable_received_by_actor())[k] = v;
  sent_by_actor_ = std::move(by_actor);
  for (auto& e : loop.take_new_episodes()) *r.add_episodes() = std::move(e);
  const std::vector<uint64_t>& lags = loop.lag_chunks();
  sent_lags_.resize(lags.size(), 0);
  for (size_t k = 0; k < lags.size(); ++k) {
    r.add_lag_chunks(lags[k] - sent_lags_[k]);
    sent_lags_[k] = lags[k];
  }
  return r;
}

void RankExchange::merge(const graphprox::proto::RankReport& r, TrainingLoop& loop) {
  graphprox::proto::LearnerRankState& s = others_[r.rank()];
  s.set_rank(r.rank());
  s.set_host(r.host());
  s.set_pid(r.pid());
  s.set_chunks_received(s.chunks_received() + r.chunks_received());
  s.set_chunks_trained(s.chunks_trained() + r.chunks_trained());
  for (const auto& [k, v] : r.dropped()) others_dropped_[k] += v;
  for (const auto& [k, v] : r.received_by_actor()) others_by_actor_[k] += v;
  for (const auto& e : r.episodes()) loop.add_episode(e);
  loop.add_lag_chunks(r.lag_chunks());
}

void RankExchange::exchange(const std::string& key, TrainingLoop& loop, const ChunkIngest& ingest) {
  if (ranks_.rank() != 0) {
    ranks_.put("report/" + key + "/" + std::to_string(ranks_.rank()),
               report(loop, ingest).SerializeAsString());
    return;
  }
  for (int k = 1; k < ranks_.world_size(); ++k) {
    graphprox::proto::RankReport r;
    if (!r.ParseFromString(ranks_.take("report/" + key + "/" + std::to_string(k))))
      throw std::runtime_error("learner rank " + std::to_string(k) + "'s report does not parse");
    merge(r, loop);
  }
}

void RankExchange::after_update(uint64_t update, TrainingLoop& loop, const ChunkIngest& ingest) {
  exchange(std::to_string(update), loop, ingest);
}

void RankExchange::add_to(graphprox::proto::Status& status, const TrainingLoop& loop,
                          const ChunkIngest& ingest) const {
  graphprox::proto::LearnerRankState& own = *status.add_ranks();
  own.set_rank(0);
  own.set_host(self_.host());
  own.set_pid(self_.pid());
  own.set_chunks_received(ingest.received());
  own.set_chunks_trained(loop.chunks_trained());
  for (const auto& [rank, s] : others_) {
    *status.add_ranks() = s;
    status.set_chunks_received(status.chunks_received() + s.chunks_received());
    status.set_chunks_trained(status.chunks_trained() + s.chunks_trained());
  }
  for (const auto& [k, v] : others_dropped_) (*status.mutable_dropped())[k] += v;
}

void RankExchange::add_to(graphprox::proto::Checkpoint& c) const {
  for (const auto& [rank, s] : others_) {
    c.set_chunks_received(c.chunks_received() + s.chunks_received());
    c.set_chunks_trained(c.chunks_trained() + s.chunks_trained());
  }
  for (const auto& [k, v] : others_dropped_) (*c.mutable_dropped())[k] += v;
}

void RankExchange::add_to(std::map<uint32_t, uint64_t>& received_by_actor) const {
  for (const auto& [k, v] : others_by_actor_) received_by_actor[k] += v;
}

}  // namespace gp
