#include "transport/dds_node.h"

namespace gp::transport {

DdsNode::DdsNode(const std::string& run_id, const std::string& sender_id,
                 const TransportSettings& settings)
    : core_(std::make_shared<NodeCore>(run_id, sender_id, settings)) {}

std::map<std::string, uint64_t> DdsNode::counters() const {
  std::map<std::string, uint64_t> total = ReceiveCounters().snapshot();
  std::lock_guard<std::mutex> lock(core_->counters_mutex);
  for (const auto& c : core_->counters) add_counts(total, c->snapshot());
  return total;
}

}  // namespace gp::transport
