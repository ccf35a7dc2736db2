#include "eval/pibt_controller.h"

#include <stdexcept>

#include "planners/plan.h"

namespace gp {
namespace {

// Under the standard rule the simulator does not keep arrived robots on their
// goals, but PIBT does (see the header): it parks them itself.
bool parks_arrivals(const WarehouseSim& sim) {
  return sim.config().goal_rule == GoalRule::kStandard && !sim.config().lifelong_goals;
}

}  // namespace

void PibtController::begin_episode(const WarehouseSim& sim, uint64_t seed) {
  if (!pibt_ || &pibt_->map() != &sim.map() || pibt_->num_robots() != sim.num_robots()) {
    pibt_ = std::make_unique<PibtStepper>(sim.map_ptr(), sim.num_robots());
    next_.assign(sim.num_robots(), -1);
  }
  pibt_->set_hold_limits(hold_limits_);
  arrived_.assign(sim.num_robots(), 0);
  if (ties_ == Ties::kSeeded) {
    pibt_->reset(sim.goals(), seed);
    return;
  }
  std::vector<float> ties(sim.num_robots());
  for (int i = 0; i < sim.num_robots(); ++i) ties[i] = sim.tie(i);
  pibt_->reset(sim.goals(), seed, ties.data());
}

const int32_t* const* PibtController::distances_around_done(const WarehouseSim& sim) {
  if (!pibt_) throw std::logic_error("PibtController::distances_around_done before begin_episode");
  if (parks_arrivals(sim)) return nullptr;
  pibt_->update_tables(sim.positions(), sim.goals(), sim.done());
  return pibt_->distance_tables();
}

const float* PibtController::priorities(const WarehouseSim& sim) {
  if (!pibt_) throw std::logic_error("PibtController::priorities before begin_episode");
  pibt_->update_priorities(sim.positions(), sim.goals(), done_for_pibt(sim));
  return pibt_->priorities();
}

const uint8_t* PibtController::held() const {
  if (!pibt_) throw std::logic_error("PibtController::held before begin_episode");
  return pibt_->held();
}

const uint8_t* PibtController::done_for_pibt(const WarehouseSim& sim) {
  if (!parks_arrivals(sim)) return sim.done();
  for (int i = 0, n = sim.num_robots(); i < n; ++i)
    arrived_[i] |= sim.positions()[i] == sim.goals()[i];
  return arrived_.data();
}

void PibtController::begin_arrivals(const WarehouseSim& sim) {
  if (!pibt_) throw std::logic_error("PibtController::begin_arrivals before begin_episode");
  arrivals_open_ = sim.config().goal_rule == GoalRule::kStay && !sim.config().lifelong_goals;
  if (arrivals_open_) pibt_->begin_arrivals(sim.positions());
}

bool PibtController::arrival_fits(int robot) {
  return !arrivals_open_ || pibt_->arrival_fits(robot);
}

void PibtController::note_arrival(int robot) {
  if (arrivals_open_) pibt_->note_arrival(robot);
}

void PibtController::end_arrivals() {
  if (arrivals_open_) pibt_->end_arrivals();
  arrivals_open_ = false;
}

void PibtController::act(const WarehouseSim& sim, const float* preferences, uint8_t* actions) {
  if (!pibt_) throw std::logic_error("PibtController::act before begin_episode");
  const int32_t* pos = sim.positions();
  pibt_->set_preferences(preferences);
  pibt_->step(pos, sim.goals(), done_for_pibt(sim), next_.data());
  pibt_->set_preferences(nullptr);
  for (int i = 0, n = sim.num_robots(); i < n; ++i) {
    actions[i] = static_cast<uint8_t>(action_between(sim.map(), pos[i], next_[i]));
  }
}

}  // namespace gp
