#pragma once
// One loader per section of a run config. Each checks the fields of its
// section that were written (a bad one fails at its line, through the
// FieldLocator) and fills its part of the RunSetup; a field not written keeps
// the default of the RunSetup's member. parse_run_config (run_config.cc)
// calls them in the order below, which is also the order problems are found.

#include "config/field_locator.h"
#include "config/run_config.h"
#include "transport_settings/security_settings.h"

namespace gp {

// map_section.cc: map { file | warehouse { ... } }, then tasks (a scenario
// is checked against the map).
void load_map_section(RunSetup& s, const FieldLocator& loc);
void load_tasks_section(RunSetup& s, const FieldLocator& loc);

// sim_section.cc: sim and its reward weights.
void load_sim_section(RunSetup& s, const FieldLocator& loc);

// planner_section.cc: planners; planner_limits.max_steps follows sim.max_steps.
void load_planner_section(RunSetup& s, const FieldLocator& loc);

// eval_section.cc: eval.
void load_eval_section(RunSetup& s, const FieldLocator& loc);

// transport_section.cc: transport; its security part is security_section.cc.
void load_transport_section(RunSetup& s, const FieldLocator& loc);
// transport.security, when enabled: this process's six files.
transport::SecuritySettings load_security_section(const proto::SecurityConfig& c,
                                                  const std::string& config_path,
                                                  const FieldLocator& loc);

// training_sections.cc: ppo, actor and imitation (config/training_config.h).
void load_ppo_section(RunSetup& s, const FieldLocator& loc);
void load_actor_section(RunSetup& s, const FieldLocator& loc);
void load_imitation_section(RunSetup& s, const FieldLocator& loc);
// floors_section.cc: floors and its curriculum.
void load_floors_section(RunSetup& s, const FieldLocator& loc);

// model_section.cc: model, its network and features (modelspec/).
void load_model_section(RunSetup& s, const FieldLocator& loc);

}  // namespace gp
