#include "learner/trainer_state.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gp {

void save_trainer_state(PpoTrainer& trainer, graphprox::proto::Checkpoint& out) {
  std::ostringstream optimizer;
  torch::serialize::OutputArchive archive;
  trainer.optimizer().save(archive);
  archive.save_to(optimizer);
  out.set_optimizer(optimizer.str());
  const ValueNorm& norm = trainer.value_norm();
  out.set_value_norm_mean(norm.running_mean);
  out.set_value_norm_mean_sq(norm.running_mean_sq);
  out.set_value_norm_debias(norm.debias);
  out.set_env_steps(trainer.env_steps());
  out.clear_trainer_rng();
  for (uint64_t word : trainer.rng().state()) out.add_trainer_rng(word);
  at::Generator torch_gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(torch_gen.mutex());
  const torch::Tensor state = torch_gen.get_state();
  out.set_torch_rng(
      std::string(static_cast<const char*>(state.data_ptr()), static_cast<size_t>(state.numel())));
}

void restore_trainer_state(const graphprox::proto::Checkpoint& c, PpoTrainer& trainer) {
  try {
    std::istringstream in(c.optimizer());
    torch::serialize::InputArchive archive;
    archive.load_from(in);
    trainer.optimizer().load(archive);
  } catch (const c10::Error& e) {
    throw std::runtime_error(std::string("optimizer state: ") + e.what_without_backtrace());
  }
  ValueNorm& norm = trainer.mutable_value_norm();
  norm.running_mean = c.value_norm_mean();
  norm.running_mean_sq = c.value_norm_mean_sq();
  norm.debias = c.value_norm_debias();
  trainer.set_env_steps(c.env_steps());
  if (c.trainer_rng_size() != 0) {
    if (c.trainer_rng_size() != 4) {
      throw std::runtime_error("trainer_rng: 4 words expected, got " +
                               std::to_string(c.trainer_rng_size()));
    }
    trainer.rng().set_state(
        {c.trainer_rng(0), c.trainer_rng(1), c.trainer_rng(2), c.trainer_rng(3)});
  }
  if (!c.torch_rng().empty()) {
    torch::Tensor state = torch::empty({static_cast<int64_t>(c.torch_rng().size())}, torch::kUInt8);
    std::memcpy(state.data_ptr(), c.torch_rng().data(), c.torch_rng().size());
    at::Generator torch_gen = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(torch_gen.mutex());
    try {
      torch_gen.set_state(state);
    } catch (const c10::Error& e) {
      throw std::runtime_error(std::string("torch_rng: ") + e.what_without_backtrace());
    }
  }
}

}  // namespace gp
