#include "eval/controller.h"

#include "eval/greedy_controller.h"
#include "eval/pibt_controller.h"
#include "eval/planner_controller.h"
#include "eval/random_controller.h"
#include "planners/cbs.h"
#include "util/input_error.h"

namespace gp {

namespace {
const char* const kMethods[] = {"random", "greedy", "pibt", "cbs"};
}  // namespace

std::string known_methods() {
  std::string out;
  for (const char* m : kMethods) out += (out.empty() ? "" : ", ") + std::string(m);
  return out;
}

bool is_classical_method(const std::string& method) {
  for (const char* m : kMethods) {
    if (method == m) return true;
  }
  return false;
}

std::unique_ptr<Controller> make_controller(const std::string& method,
                                            const MethodOptions& options) {
  if (method == "random") return std::make_unique<RandomController>();
  if (method == "greedy") return std::make_unique<GreedyController>(options.greedy_epsilon);
  if (method == "pibt") return std::make_unique<PibtController>();
  if (method == "cbs") {
    return std::make_unique<PlannerController>(std::make_unique<CbsPlanner>(), options.limits);
  }
  throw InputError("--method", 0,
                   "unknown method '" + method + "' (known: " + known_methods() + ")");
}

}  // namespace gp
