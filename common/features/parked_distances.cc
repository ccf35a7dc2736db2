#include "features/parked_distances.h"

#include <algorithm>

#include "warehouse/bfs.h"

namespace gp {
namespace {

uint64_t mix(uint64_t h, uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h * 0xff51afd7ed558ccdULL;
}

}  // namespace

ParkedDistances::ParkedDistances(std::shared_ptr<const GridMap> map, size_t max_bytes)
    : map_(std::move(map)),
      max_tables_(std::max<size_t>(
          1, max_bytes / (sizeof(int32_t) * static_cast<size_t>(std::max(1, map_->num_nodes()))))),
      blocked_(static_cast<size_t>(map_->num_nodes()), 0) {}

void ParkedDistances::set_parked(const int32_t* nodes, int count) {
  for (int32_t v : parked_) blocked_[v] = 0;
  parked_.assign(nodes, nodes + count);
  std::sort(parked_.begin(), parked_.end());
  parked_hash_ = 0;
  for (int32_t v : parked_) {
    blocked_[v] = 1;
    parked_hash_ = mix(parked_hash_, static_cast<uint64_t>(v));
  }
}

const int32_t* ParkedDistances::to(int goal) {
  const uint64_t key = mix(parked_hash_, static_cast<uint64_t>(goal) + 1);
  auto it = tables_.find(key);
  if (it != tables_.end() && it->second.goal == goal && it->second.parked == parked_)
    return it->second.dist.data();
  if (it == tables_.end() && tables_.size() >= max_tables_) {
    tables_.clear();
    it = tables_.end();
  }
  Table& t = it == tables_.end() ? tables_[key] : it->second;
  t.goal = goal;
  t.parked = parked_;
  t.dist.resize(static_cast<size_t>(map_->num_nodes()));
  bfs_distances_into(*map_, goal, t.dist.data(), queue_, blocked_.data());
  ++computed_;
  return t.dist.data();
}

}  // namespace gp
