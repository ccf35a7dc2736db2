#pragma once
// Internal to common/transport: the DDS entities of one node, shared by the
// node and the writers and readers it made so that none outlives the
// participant's deletion unknowingly. Use DdsNode, Writer and Reader.

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "transport/dds_domain.h"
#include "transport/receive_counters.h"
#include "transport/topics.h"
#include "transport_settings/transport_settings.h"

namespace gp::transport {

struct NodeCore {
  NodeCore(std::string run_id, std::string sender_id, const TransportSettings& settings);
  ~NodeCore() { shutdown(); }
  NodeCore(const NodeCore&) = delete;
  NodeCore& operator=(const NodeCore&) = delete;

  // Deletes the participant and with it every publisher, subscriber, topic,
  // writer, reader, condition and waitset; then releases the domain.
  // Idempotent and safe from any thread.
  void shutdown();
  bool closed() const { return closed_.load(std::memory_order_acquire); }
  dds_entity_t topic(Topic t) const { return topics[static_cast<int>(t)]; }

  const std::string run_id;
  const std::string sender_id;
  const std::string partition;
  const TransportSettings settings;

  std::unique_ptr<DomainRef> domain;
  dds_entity_t participant = 0;
  dds_entity_t publisher = 0;
  dds_entity_t subscriber = 0;
  std::array<dds_entity_t, 5> topics{};

  std::mutex counters_mutex;
  std::vector<std::shared_ptr<const ReceiveCounters>> counters;  // one per reader

 private:
  std::mutex shutdown_mutex_;
  std::atomic<bool> closed_{false};
};

// A writer, reader, condition or waitset of a node, deleted with its owner
// (a reader left behind would stall reliable writers once its queue fills),
// unless the node's shutdown already deleted it. Move-only.
class OwnedEntity {
 public:
  OwnedEntity() = default;
  OwnedEntity(std::shared_ptr<NodeCore> core, dds_entity_t entity)
      : core_(std::move(core)), entity_(entity) {}
  ~OwnedEntity() { reset(); }
  OwnedEntity(OwnedEntity&& o) noexcept : core_(std::move(o.core_)), entity_(o.entity_) {
    o.entity_ = 0;
  }
  OwnedEntity& operator=(OwnedEntity&& o) noexcept {
    if (this != &o) {
      reset();
      core_ = std::move(o.core_);
      entity_ = o.entity_;
      o.entity_ = 0;
    }
    return *this;
  }
  dds_entity_t get() const { return entity_; }
  NodeCore& core() const { return *core_; }
  void reset();

 private:
  std::shared_ptr<NodeCore> core_;
  dds_entity_t entity_ = 0;
};

}  // namespace gp::transport
