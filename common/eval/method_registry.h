#pragma once
// The methods eval, plan and render can run, by name: each says what it is,
// what it promises and how to build its Controller. A library registers its
// methods with one function (eval/classical_methods.h, policy/learned_methods.h);
// the command line calls those once (cli/methods.h), and
// tests/controller_conformance_test.cc runs every registered method through
// the same checks.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/controller.h"

namespace gp {

// The decoding the command line asks of a learned method; what it leaves
// unset comes from the policy file.
struct DecodingRequest {
  std::optional<PolicyMode> mode;
  std::optional<double> temperature;
  std::optional<std::string> order;  // --policy-order: simultaneous, ranked or reserved
};

// What a method's factory gets.
struct MethodRequest {
  std::string method;       // the name asked for
  MethodOptions options;    // planner limits, greedy epsilon
  std::string policy_path;  // methods with a policy_kind: the policy file to run
  DecodingRequest decoding;
};

struct MethodInfo {
  std::string name;
  std::string description;  // one line
  // Promises no vertex or swap conflict: the simulator counts no collision.
  bool collision_free = false;
  // Solves the whole instance in begin_episode (a plan, replayed by act()).
  bool plans_ahead = false;
  // The policy kind it runs ("graphprox"); empty for methods without one.
  std::string policy_kind;
  std::function<std::unique_ptr<Controller>(const MethodRequest&)> make;
};

class MethodRegistry {
 public:
  // Throws std::logic_error for a name already registered.
  void add(MethodInfo method);
  const MethodInfo* find(const std::string& name) const;  // nullptr if unknown
  const std::vector<MethodInfo>& methods() const { return methods_; }
  // Every name in registration order, comma separated, for --help and errors.
  std::string names() const;

 private:
  std::vector<MethodInfo> methods_;
};

}  // namespace gp
