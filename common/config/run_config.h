#pragma once
// Loads a run configuration (proto RunConfig in Protobuf text format) and
// resolves it into the objects the rest of GraphProx uses: the map, the task
// source, the simulator settings and the model spec. Paths inside a config
// are relative to the config file's folder.
//
// Every problem is an InputError naming the file, the line and the field,
// for example "configs/x.textproto:7: robots: must be at least 1, got 0".
// Problems inside a referenced .map or .scen name that file and its line.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "config.pb.h"
#include "config/training_config.h"
#include "modelspec/model_spec.h"
#include "planners/planner.h"
#include "sim/sim_config.h"
#include "transport_settings/transport_settings.h"
#include "warehouse/grid_map.h"
#include "warehouse/lifelong_tasks.h"
#include "warehouse/movingai.h"
#include "warehouse/tasks.h"

namespace gp {

namespace proto = ::graphprox::proto;

struct RunSetup {
  std::string config_path;  // empty when built from command-line flags
  proto::RunConfig config;  // as written (defaults are not filled in)
  std::string run_id = "graphprox";
  std::shared_ptr<const GridMap> map;
  std::string map_source;            // the .map path or the generator settings
  std::optional<Scenario> scenario;  // set when tasks come from a .scen
  // Set when tasks come from a Robot Runners problem; `starts` are its first
  // `robots` agents as nodes (sim.lifelong_tasks holds its task queue).
  std::optional<RobotRunnersProblem> robot_runners;
  std::vector<int32_t> starts;
  int robots = 0;
  SimConfig sim;
  int sim_goal_rule_line = 0;    // where sim.goal_rule is set (0: not set)
  PlannerLimits planner_limits;  // planners.*; max_steps follows sim.max_steps
  double greedy_epsilon = 0.1;
  int eval_episodes = 100;
  uint64_t eval_seed = 1;
  uint64_t seed = 0;
  // transport.*; GRAPHPROX_SECURITY_IDENTITY is applied here (it picks the
  // security files), GRAPHPROX_DDS_DOMAIN by the node's owner.
  transport::TransportSettings transport;
  PpoConfig ppo;
  ImitationConfig imitation;  // imitation.*: expert labels; none by default
  ActorConfig actor;
  // floors.*: set when actors train on a new floor every episode (map,
  // robots and tasks then only serve evaluation and the status).
  std::optional<TrainingFloorsConfig> floors;
  ModelSpec model;  // model.*: the network to train and its features, validated

  // Tasks for this setup, seeded. Robots and map are already validated.
  std::unique_ptr<TaskSource> make_tasks(uint64_t task_seed) const;
};

RunSetup load_run_config(const std::string& path);
RunSetup parse_run_config(const std::string& text, const std::string& path);
// load_run_config for training (train, the actor, the learner): also refuses
// settings that only evaluation takes (sim.goal_rule "standard": the
// rollouts, their chunks and the learner's returns assume the stay rule).
RunSetup load_training_config(const std::string& path);

// A setup from --map / --scen / --agents flags. map_path may be empty when
// scen_path is given (the scenario names its map). Errors name the flag.
RunSetup setup_from_files(const std::string& map_path, const std::string& scen_path, int robots);

// Overrides the number of robots (for example --agents on top of a config),
// re-checking it against the map or scenario. `origin` names the flag.
void set_robots(RunSetup& setup, int robots, const std::string& origin, int line);

// Largest number of robots the setup's task source can place.
int max_robots(const RunSetup& setup);

}  // namespace gp
