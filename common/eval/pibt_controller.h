#pragma once
// PIBT run online as a Controller (method "pibt"): each act() computes one
// PIBT step from the simulator's current positions, goals and done flags, so
// the decision time measured per step is PIBT's real per-step time. Its moves
// never conflict, so the simulator counts zero collisions. See
// planners/pibt.h for the algorithm and its paper. Under the standard goal
// rule it still keeps every robot that arrived on its goal (the stay rule's
// moves are legal under the standard rule; textbook PIBT, which lets them be
// pushed off again, livelocks far more often on these floors).

#include <memory>
#include <vector>

#include "eval/controller.h"
#include "planners/pibt.h"

namespace gp {

class PibtController final : public Controller {
 public:
  // Where the robots' initial tie-breakers come from: drawn from the
  // episode's seed (the pibt method), or the simulator's own per-robot ties,
  // which the learned policies see as inputs (the +pibt methods).
  enum class Ties { kSeeded, kSimulator };

  explicit PibtController(Ties ties = Ties::kSeeded) : ties_(ties) {}
  std::string name() const override { return "pibt"; }
  // Seeds PIBT's tie-breaking; distance tables are kept across episodes on
  // the same map.
  void begin_episode(const WarehouseSim& sim, uint64_t seed) override;
  void act(const WarehouseSim& sim, uint8_t* actions) override { act(sim, nullptr, actions); }
  // One step in which robots break ties among equally short moves by
  // `preferences` (N x 5, PibtStepper::set_preferences); null for none.
  void act(const WarehouseSim& sim, const float* preferences, uint8_t* actions);
  // For a caller that featurises this step before act(): PIBT's tables
  // brought up to the robots done now (PibtStepper::update_tables), robot i's
  // distances to its goal around them, valid until act(). Null under the
  // standard goal rule, where PIBT parks robots the simulator does not.
  const int32_t* const* distances_around_done(const WarehouseSim& sim);
  // For a caller that featurises this step before act(): every robot's PIBT
  // priority for this step (PibtStepper::update_priorities), valid until
  // act(). A policy that reads PIBT's priorities (FeatureSpec::pibt_priority)
  // gets them here, and still calls act() every step, even where it moves
  // the robots itself, so that PIBT's priorities follow the robots.
  const float* priorities(const WarehouseSim& sim);
  // After priorities(), for the same step: the robots PIBT's goal rule holds
  // back from their goals (PibtStepper::held), valid until act().
  const uint8_t* held() const;
  // After act(), for a policy that then moves the robots itself, robot by
  // robot (FeatureSpec::hold_joint_arrivals): PibtStepper's joint arrivals
  // for the state act() planned. Only where robots park on their goals (the
  // stay rule, one-shot goals); elsewhere arrival_fits() is always true.
  void begin_arrivals(const WarehouseSim& sim);
  bool arrival_fits(int robot);
  void note_arrival(int robot);
  void end_arrivals();
  // PibtStepper::set_hold_limits, for every episode from the next
  // begin_episode().
  void set_hold_limits(HoldLimits limits) { hold_limits_ = limits; }

 private:
  // The done flags PIBT plans with: the simulator's, or under the standard
  // rule the robots that reached their goals this episode.
  const uint8_t* done_for_pibt(const WarehouseSim& sim);

  Ties ties_;
  HoldLimits hold_limits_;
  std::unique_ptr<PibtStepper> pibt_;
  std::vector<int32_t> next_;
  std::vector<uint8_t> arrived_;  // standard rule: reached its goal this episode
  bool arrivals_open_ = false;    // begin_arrivals() ran where robots park
};

}  // namespace gp
