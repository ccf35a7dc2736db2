#pragma once
// When a robot is finished with its goal: the rule the simulator, the
// planners and the plan validator share.

namespace gp {

enum class GoalRule {
  kStay,      // on arrival it is done and stays for good (the project's default)
  kStandard,  // textbook MAPF: it may leave again; all must be on their goals at once
};

inline const char* to_string(GoalRule rule) {
  return rule == GoalRule::kStandard ? "standard" : "stay";
}

}  // namespace gp
