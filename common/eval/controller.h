#pragma once
// A Controller is anything that drives the robots of one episode: a learned
// policy, a random walk, or a planner whose plan is replayed. Evaluation,
// rendering and plan export all run methods through this one interface, so
// planners and policies are measured by the same simulator code.
//
// Call order per episode: begin_episode() once, then act() once per step
// until the simulator says the episode is over.

#include <cstdint>
#include <memory>
#include <string>

#include "planners/planner.h"
#include "sim/warehouse_sim.h"

namespace gp {

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;

  // Called after sim.reset(). Planners solve the whole instance here.
  // `seed` is the episode's seed for any randomness of the method.
  virtual void begin_episode(const WarehouseSim& sim, uint64_t seed) = 0;

  // Writes one action per robot for the current step.
  virtual void act(const WarehouseSim& sim, uint8_t* actions) = 0;

  // True when the method gave up within its own compute limit (a planner
  // timing out) for the current episode.
  virtual bool timed_out() const { return false; }
};

// How a learned policy picks actions in evaluation.
enum class PolicyMode {
  kSample,  // draw from the policy with the episode's seed (as in training)
  kArgmax,  // the most likely action (ties: the lowest action index)
};

// How a learned method turns its policy into actions.
struct PolicySampling {
  PolicyMode mode = PolicyMode::kArgmax;
  // kSample draws from softmax(logits / temperature): 1 is the policy as
  // trained, below 1 sharper (towards argmax), above 1 flatter.
  double temperature = 1.0;
  // Moves that would collide become waits before the step (eval/conflict_shield.h).
  bool shield = false;
  // Instead of sampling: PIBT whose robots break ties among equally short
  // moves by the policy's probabilities (PibtStepper::set_preferences;
  // collision-free by construction; mode and temperature do not matter).
  bool pibt = false;
  // Ranked decoding: the robots choose in PIBT's order, each one's intent
  // exchange reading the moves chosen by those that outrank it
  // (model/actor_critic.h); needs a network with intent exchange; ignored
  // under pibt.
  bool ranked = false;
  // With ranked: a robot never takes a move onto the cell a robot above it
  // has chosen, nor swaps with one; left with no other move it waits
  // (ModelInputs::reserve). Decoding order "reserved".
  bool reserve = false;
};

// Settings of the methods, from the config's `planners` section and flags.
struct MethodOptions {
  PlannerLimits limits;         // CBS and other planners
  double greedy_epsilon = 0.1;  // greedy: chance of a random legal move
};

// A method without a policy (eval/classical_methods.h) by name ("random",
// ...). Throws InputError("--method") for an unknown name.
std::unique_ptr<Controller> make_controller(const std::string& method,
                                            const MethodOptions& options = {});

}  // namespace gp
