#include "eval/classical_methods.h"

#include "eval/greedy_controller.h"
#include "eval/pibt_controller.h"
#include "eval/planner_controller.h"
#include "eval/random_controller.h"
#include "planners/cbs.h"
#include "planners/lacam.h"
#include "planners/prioritized.h"

namespace gp {

// Each line: name, description, collision_free, plans_ahead, policy_kind, factory
// (eval/method_registry.h).
void register_classical_methods(MethodRegistry& r) {
  r.add({"random", "each robot a uniformly random legal action", false, false, "",
         [](const MethodRequest&) { return std::make_unique<RandomController>(); }});
  r.add({"greedy", "each robot a free neighbour closer to its goal (the sanity floor)", false,
         false, "", [](const MethodRequest& q) {
           return std::make_unique<GreedyController>(q.options.greedy_epsilon);
         }});
  r.add({"pibt", "Priority Inheritance with Backtracking, one step at a time", true, false, "",
         [](const MethodRequest&) { return std::make_unique<PibtController>(); }});
  r.add({"cbs", "Conflict-Based Search, the whole instance planned ahead", true, true, "",
         [](const MethodRequest& q) {
           return std::make_unique<PlannerController>(std::make_unique<CbsPlanner>(),
                                                      q.options.limits);
         }});
  r.add({"lacam", "LaCAM, search over configurations with PIBT as successor generator (complete)",
         true, true, "", [](const MethodRequest& q) {
           return std::make_unique<PlannerController>(std::make_unique<LacamPlanner>(),
                                                      q.options.limits);
         }});
  r.add({"pp",
         "prioritised planning, space-time A* robot by robot; a robot walled off goes first next "
         "attempt",
         true, true, "", [](const MethodRequest& q) {
           return std::make_unique<PlannerController>(std::make_unique<PrioritizedPlanner>(),
                                                      q.options.limits);
         }});
  r.add({"lacam-star",
         "LaCAM*, LaCAM refining its plan's sum of costs for the whole time limit (anytime)", true,
         true, "", [](const MethodRequest& q) {
           return std::make_unique<PlannerController>(
               std::make_unique<LacamPlanner>(0, /*anytime=*/true), q.options.limits);
         }});
}

}  // namespace gp
