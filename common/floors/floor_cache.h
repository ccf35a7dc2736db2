#pragma once
// The learner's floors: each floor a chunk carries is rebuilt once and kept
// by fingerprint, so the receive thread validates against it and the
// training thread featurises on the same map. Least recently used floors are
// forgotten beyond the capacity. Thread-safe.
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "warehouse/grid_map.h"
#include "wire.pb.h"

namespace gp {

class FloorCache {
 public:
  explicit FloorCache(size_t capacity = 256) : capacity_(capacity < 1 ? 1 : capacity) {}

  // The map of `floor`, which must have fingerprint `hash`. On a malformed
  // floor or another fingerprint: nullptr, and `error` says why.
  std::shared_ptr<const GridMap> resolve(const graphprox::proto::Floor& floor, uint64_t hash,
                                         std::string& error);
  // A floor resolved before and not yet forgotten, else nullptr. A floor
  // known under `hash` is compared cell by cell with the one given, not rebuilt.
  std::shared_ptr<const GridMap> find(uint64_t hash);
  size_t size() const;

 private:
  void touch(uint64_t hash);

  size_t capacity_;
  mutable std::mutex mutex_;
  std::list<uint64_t> order_;  // most recently used first
  struct Entry {
    std::shared_ptr<const GridMap> map;
    graphprox::proto::Floor floor;  // as first received: a chunk must carry the same
    std::list<uint64_t>::iterator at;
  };
  std::unordered_map<uint64_t, Entry> maps_;
};

}  // namespace gp
