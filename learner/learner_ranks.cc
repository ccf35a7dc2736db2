#include "learner/learner_ranks.h"

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <cstring>
#include <stdexcept>

#include "util/clock.h"
#include "util/input_error.h"

namespace gp {

struct LearnerRanks::Group {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;
};

std::pair<std::string, uint16_t> parse_rendezvous(const std::string& value) {
  const size_t colon = value.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == value.size())
    throw InputError("--rendezvous", 0, "'" + value + "' is not HOST:PORT");
  const std::string port = value.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (*end != '\0' || p < 1 || p > 65535)
    throw InputError("--rendezvous", 0, "'" + value + "': port '" + port + "' is not 1..65535");
  return {value.substr(0, colon), static_cast<uint16_t>(p)};
}

void check_rank_options(const RankOptions& o) {
  if (o.world_size < 1)
    throw InputError("--world-size", 0, std::to_string(o.world_size) + " is below 1");
  if (o.rank < 0 || o.rank >= o.world_size)
    throw InputError("--rank", 0,
                     std::to_string(o.rank) + " is outside 0.." + std::to_string(o.world_size - 1) +
                         " (--world-size " + std::to_string(o.world_size) + ")");
  if (o.world_size > 1 && o.rendezvous.empty())
    throw InputError("--rendezvous", 0,
                     "needed with --world-size " + std::to_string(o.world_size) +
                         ": HOST:PORT where rank 0 serves the ranks' store");
  if (o.world_size > 1) parse_rendezvous(o.rendezvous);
  if (!(o.timeout_s > 0))
    throw InputError("--rank-timeout", 0, std::to_string(o.timeout_s) + " is not positive");
}

LearnerRanks::LearnerRanks(const RankOptions& o)
    : rank_(o.rank), world_size_(o.world_size), group_(std::make_unique<Group>()) {
  check_rank_options(o);
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(o.timeout_s * 1000));
  const auto [host, port] = parse_rendezvous(o.rendezvous);
  c10d::TCPStoreOptions store;
  store.port = port;
  store.isServer = rank_ == 0;
  store.numWorkers = static_cast<size_t>(world_size_);
  store.waitWorkers = true;
  store.timeout = timeout;
  try {
    group_->store = c10::make_intrusive<c10d::TCPStore>(host, store);
    auto options = c10d::ProcessGroupGloo::Options::create(timeout);
    options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(o.address));
    group_->gloo =
        c10::make_intrusive<c10d::ProcessGroupGloo>(group_->store, rank_, world_size_, options);
  } catch (const std::exception& e) {
    throw std::runtime_error("learner rank " + std::to_string(rank_) + " of " +
                             std::to_string(world_size_) + ": could not join the ranks at " +
                             o.rendezvous + " (address " + o.address + "): " + e.what());
  }
}

LearnerRanks::~LearnerRanks() = default;

void LearnerRanks::reduce(double* values, size_t count, bool max) {
  if (count == 0) return;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<at::Tensor> t = {
      torch::from_blob(values, {static_cast<int64_t>(count)}, torch::kFloat64)};
  c10d::AllreduceOptions options;
  options.reduceOp = max ? c10d::ReduceOp::MAX : c10d::ReduceOp::SUM;
  group_->gloo->allreduce(t, options)->wait();
  seconds_ += seconds_since(t0);
}

void LearnerRanks::sum(double* values, size_t count) { reduce(values, count, false); }
void LearnerRanks::max(double* values, size_t count) { reduce(values, count, true); }

void LearnerRanks::sum_gradients(const std::vector<torch::Tensor>& parameters) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<torch::Tensor> grads;
  grads.reserve(parameters.size());
  for (const torch::Tensor& p : parameters) {
    torch::Tensor g = p.mutable_grad();
    if (!g.defined()) {
      g = torch::zeros_like(p);
      p.mutable_grad() = g;
    }
    grads.push_back(g.reshape({-1}));
  }
  std::vector<at::Tensor> flat = {torch::cat(grads)};
  group_->gloo->allreduce(flat)->wait();
  int64_t at = 0;
  for (const torch::Tensor& p : parameters) {
    const int64_t n = p.numel();
    p.mutable_grad().copy_(flat[0].narrow(0, at, n).view(p.sizes()));
    at += n;
  }
  seconds_ += seconds_since(t0);
}

double LearnerRanks::take_seconds() {
  const double s = seconds_;
  seconds_ = 0.0;
  return s;
}

void LearnerRanks::put(const std::string& key, const std::string& bytes) {
  group_->store->set(key, std::vector<uint8_t>(bytes.begin(), bytes.end()));
}

std::string LearnerRanks::get(const std::string& key) {
  const std::vector<uint8_t> bytes = group_->store->get(key);
  return std::string(bytes.begin(), bytes.end());
}

std::string LearnerRanks::take(const std::string& key) {
  std::string bytes = get(key);
  group_->store->deleteKey(key);
  return bytes;
}

}  // namespace gp
