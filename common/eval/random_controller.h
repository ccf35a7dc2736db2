#pragma once
// The random-walk baseline as a Controller.

#include "eval/controller.h"
#include "util/rng.h"

namespace gp {

class RandomController final : public Controller {
 public:
  std::string name() const override { return "random"; }
  void begin_episode(const WarehouseSim& sim, uint64_t seed) override;
  void act(const WarehouseSim& sim, uint8_t* actions) override;

 private:
  Rng rng_;
};

}  // namespace gp
