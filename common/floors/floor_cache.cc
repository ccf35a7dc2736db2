#include "floors/floor_cache.h"

#include <stdexcept>

#include "floors/floor_message.h"

namespace gp {

void FloorCache::touch(uint64_t hash) {
  Entry& e = maps_.at(hash);
  order_.splice(order_.begin(), order_, e.at);
}

std::shared_ptr<const GridMap> FloorCache::find(uint64_t hash) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = maps_.find(hash);
  if (it == maps_.end()) return nullptr;
  touch(hash);
  return it->second.map;
}

std::shared_ptr<const GridMap> FloorCache::resolve(const graphprox::proto::Floor& floor,
                                                   uint64_t hash, std::string& error) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = maps_.find(hash);
    if (it != maps_.end()) {
      const graphprox::proto::Floor& known = it->second.floor;
      if (known.width() != floor.width() || known.height() != floor.height() ||
          known.cells() != floor.cells()) {
        error = "the floor differs from the one known under fingerprint " + std::to_string(hash);
        return nullptr;
      }
      touch(hash);
      return it->second.map;
    }
  }
  std::shared_ptr<const GridMap> map;
  try {
    map = std::make_shared<const GridMap>(read_floor(floor));
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return nullptr;
  }
  if (map->fingerprint() != hash) {
    error = "floor fingerprint " + std::to_string(map->fingerprint()) + ", the chunk says " +
            std::to_string(hash);
    return nullptr;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (maps_.count(hash)) return maps_.at(hash).map;  // another thread got there first
  order_.push_front(hash);
  Entry entry{map, floor, order_.begin()};
  entry.floor.clear_name();
  maps_.emplace(hash, std::move(entry));
  while (maps_.size() > capacity_) {
    maps_.erase(order_.back());
    order_.pop_back();
  }
  return map;
}

size_t FloorCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return maps_.size();
}

}  // namespace gp
