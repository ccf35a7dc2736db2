#include "learner/checkpoint_store.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "util/atomic_file.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPrefix = "checkpoint-";
constexpr const char* kSuffix = ".pb";

bool is_checkpoint_name(const std::string& name) {
  const std::string prefix = kPrefix, suffix = kSuffix;
  if (name.size() <= prefix.size() + suffix.size()) return false;
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  return std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

CheckpointStore::CheckpointStore(const std::string& run_dir, int keep)
    : dir_((fs::path(run_dir) / "checkpoints").string()), keep_(std::max(1, keep)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error(dir_ + ": cannot create the checkpoint folder: " + ec.message());
  // A learner killed mid-write leaves its temporary file ("<name>.tmp.<pid>").
  std::vector<fs::path> unfinished;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    const size_t tmp = name.find(".tmp.");
    if (tmp != std::string::npos && is_checkpoint_name(name.substr(0, tmp)))
      unfinished.push_back(entry.path());
  }
  for (const fs::path& p : unfinished) {
    spdlog::warn("{}: removing a checkpoint write that never finished", p.string());
    fs::remove(p, ec);
  }
}

std::vector<std::string> CheckpointStore::list() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (is_checkpoint_name(name)) names.push_back(name);
  }
  // Zero-padded versions sort by name.
  std::sort(names.begin(), names.end());
  return names;
}

std::string CheckpointStore::save(const graphprox::proto::Checkpoint& checkpoint) {
  char name[64];
  std::snprintf(name, sizeof name, "%s%012llu%s", kPrefix,
                static_cast<unsigned long long>(checkpoint.policy_version()), kSuffix);
  const std::string path = (fs::path(dir_) / name).string();
  write_file_atomically(path, checkpoint.SerializeAsString());
  std::vector<std::string> names = list();
  for (size_t i = 0; i + static_cast<size_t>(keep_) < names.size(); ++i) {
    std::error_code ec;
    fs::remove(fs::path(dir_) / names[i], ec);
  }
  return path;
}

std::optional<std::pair<std::string, graphprox::proto::Checkpoint>> CheckpointStore::newest()
    const {
  std::vector<std::string> names = list();
  for (auto it = names.rbegin(); it != names.rend(); ++it) {
    const std::string path = (fs::path(dir_) / *it).string();
    graphprox::proto::Checkpoint c;
    try {
      if (c.ParseFromString(read_file(path))) return std::make_pair(path, c);
    } catch (const std::runtime_error& e) {
      spdlog::warn("{}", e.what());
    }
    spdlog::warn("{}: not a readable checkpoint, trying an older one", path);
  }
  return std::nullopt;
}

}  // namespace gp
