#pragma once
// One process's membership of a GraphProx run on DDS: a participant in the
// configured domain, a publisher and a subscriber in the run's partition
// ("graphprox.<run id>") and the five topics. Writers and readers come from
// here. Without CYCLONEDDS_URI the domain is loopback-only (dds_domain.h).
//
//   DdsNode node(setup.run_id, "actor-3", setup.transport);
//   TrajectoryWriter chunks = node.writer<proto::TrajectoryChunk>();
//   WeightsReader weights = node.reader<proto::PolicyWeights>();
//   chunks.write(chunk);
//   if (auto w = weights.take(0.1)) use(w->message);
//   ...
//   node.shutdown();  // also in the destructor; deletes every entity
//
// A process that exits without deleting its participant stalls its peers'
// reliable writers for the lease duration (10 s): call shutdown() on every
// exit path, signals included (stop_signals.h turns SIGINT/SIGTERM into a
// flag the main loop polls).
//
// Sample sizes (Cyclone 0.10.2 on loopback, graphprox bench transport):
// every payload goes as one sample. Up to about 900 kB that runs at hundreds
// of MB/s; from 1 MB on (most likely once a sample stops fitting Cyclone's
// default 1 MiB receive buffer) only about 100-150 samples/s, still ample
// for weights sent once per update, but split anything sent often.
// The receive limits are transport.max_*_bytes (transport_settings.h).

#include <map>
#include <memory>
#include <string>

#include "transport/reader.h"
#include "transport/writer.h"
#include "transport_settings/transport_settings.h"

namespace gp::transport {

class DdsNode {
 public:
  // Throws TransportError when DDS refuses (for example no participant
  // index left), std::invalid_argument for a bad run or sender id.
  DdsNode(const std::string& run_id, const std::string& sender_id,
          const TransportSettings& settings = {});
  ~DdsNode() { shutdown(); }
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  template <class Msg>
  Writer<Msg> writer() {
    return Writer<Msg>(core_);
  }
  template <class Msg>
  Reader<Msg> reader() {
    return Reader<Msg>(core_);
  }
  EnvelopeWriter raw_writer(Topic topic) { return EnvelopeWriter(core_, topic); }

  // Receive counters summed over every reader this node made (by name, see
  // receive_counters.h), for the learner's status.
  std::map<std::string, uint64_t> counters() const;

  // Deletes every DDS entity of this node; writers and readers still held
  // then fail (writes throw, takes return nothing). Idempotent, thread-safe.
  void shutdown() { core_->shutdown(); }
  bool is_shut_down() const { return core_->closed(); }

  const std::string& run_id() const { return core_->run_id; }
  const std::string& sender_id() const { return core_->sender_id; }
  const std::string& partition() const { return core_->partition; }
  const TransportSettings& settings() const { return core_->settings; }

 private:
  std::shared_ptr<NodeCore> core_;
};

}  // namespace gp::transport
