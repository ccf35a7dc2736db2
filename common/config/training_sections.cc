// The ppo and actor sections: the learner's PPO and the actor's rollout
// settings (config/training_config.h).
#include "config/sections.h"

#include <string>

#include "config/field_checks.h"

namespace gp {
namespace {

// ppo.lr_schedule and ppo.env_step_budget, which the linear schedule needs.
void load_lr_schedule(const proto::PpoConfig& p, PpoConfig& o, const FieldLocator& loc) {
  if (p.has_lr_schedule()) {
    if (p.lr_schedule() == "constant") {
      o.lr_schedule = LrSchedule::kConstant;
    } else if (p.lr_schedule() == "linear") {
      o.lr_schedule = LrSchedule::kLinear;
    } else {
      loc.fail("ppo.lr_schedule",
               "must be \"constant\" or \"linear\", got \"" + p.lr_schedule() + "\"");
    }
  }
  if (p.has_env_step_budget()) o.env_step_budget = p.env_step_budget();
  if (o.lr_schedule == LrSchedule::kLinear && o.env_step_budget == 0) {
    loc.fail("ppo.lr_schedule", "\"linear\" needs ppo.env_step_budget > 0");
  }
}

}  // namespace

void load_ppo_section(RunSetup& s, const FieldLocator& loc) {
  const proto::PpoConfig& p = s.config.ppo();
  PpoConfig& o = s.ppo;
  const std::string f = "ppo.";
  if (p.has_learning_rate())
    o.learning_rate = checked_real(loc, f + "learning_rate", p.learning_rate(), 0, 1, true, false);
  load_lr_schedule(p, o, loc);
  if (p.has_gamma()) o.gamma = checked_real(loc, f + "gamma", p.gamma(), 0, 1, false, false);
  if (p.has_gae_lambda())
    o.gae_lambda = checked_real(loc, f + "gae_lambda", p.gae_lambda(), 0, 1, false, false);
  if (p.has_clip()) o.clip = checked_real(loc, f + "clip", p.clip(), 0, 1, true, true);
  if (p.has_value_clip())
    o.value_clip = checked_real(loc, f + "value_clip", p.value_clip(), 0, 1e6, false, false);
  if (p.has_value_coef())
    o.value_coef = checked_real(loc, f + "value_coef", p.value_coef(), 0, 1e3, false, false);
  if (p.has_entropy_coef())
    o.entropy_coef = checked_real(loc, f + "entropy_coef", p.entropy_coef(), 0, 1, false, false);
  if (p.has_epochs()) o.epochs = checked_uint(loc, f + "epochs", p.epochs());
  if (p.has_minibatches()) o.minibatches = checked_uint(loc, f + "minibatches", p.minibatches());
  if (p.has_max_grad_norm()) {
    o.max_grad_norm =
        checked_real(loc, f + "max_grad_norm", p.max_grad_norm(), 0, 1e6, false, false);
  }
  if (p.has_value_norm()) o.value_norm = p.value_norm();
  if (p.has_adam_eps())
    o.adam_eps = checked_real(loc, f + "adam_eps", p.adam_eps(), 0, 1, true, true);
  if (p.has_batch_chunks())
    o.batch_chunks = checked_uint(loc, f + "batch_chunks", p.batch_chunks());
  if (p.has_max_policy_lag())
    o.max_policy_lag = checked_uint(loc, f + "max_policy_lag", p.max_policy_lag());
}

void load_actor_section(RunSetup& s, const FieldLocator& loc) {
  const proto::ActorConfig& a = s.config.actor();
  if (a.has_envs()) s.actor.envs = checked_uint(loc, "actor.envs", a.envs());
  if (a.has_chunk_steps())
    s.actor.chunk_steps = checked_uint(loc, "actor.chunk_steps", a.chunk_steps());
  if (a.has_collects_per_version()) {
    s.actor.collects_per_version =
        checked_uint(loc, "actor.collects_per_version", a.collects_per_version());
  }
}

void load_imitation_section(RunSetup& s, const FieldLocator& loc) {
  if (!s.config.has_imitation()) return;
  const proto::ImitationConfig& m = s.config.imitation();
  ImitationConfig& o = s.imitation;
  const std::string f = "imitation.";
  if (m.has_expert()) {
    if (m.expert() == "pibt") {
      o.expert = Expert::kPibt;
    } else if (m.expert() == "pp") {
      o.expert = Expert::kPp;
    } else if (m.expert() == "none") {
      o.expert = Expert::kNone;
    } else {
      loc.fail(f + "expert", "must be \"pibt\", \"pp\" or \"none\", got \"" + m.expert() + "\"");
    }
  }
  if (m.has_expert_episodes()) {
    o.expert_episodes =
        checked_real(loc, f + "expert_episodes", m.expert_episodes(), 0, 1, false, false);
  }
  if (m.has_loss_coef())
    o.loss_coef = checked_real(loc, f + "loss_coef", m.loss_coef(), 0, 1e3, false, false);
  if (m.has_ppo_coef())
    o.ppo_coef = checked_real(loc, f + "ppo_coef", m.ppo_coef(), 0, 1e3, false, false);
  if (m.has_pibt_loss_coef()) {
    o.pibt_loss_coef =
        checked_real(loc, f + "pibt_loss_coef", m.pibt_loss_coef(), 0, 1e3, false, false);
    if (o.expert != Expert::kPp) {
      loc.fail(f + "pibt_loss_coef",
               "needs imitation.expert \"pp\" (with \"pibt\" every label is PIBT's: use "
               "loss_coef), got " +
                   config_number(o.pibt_loss_coef));
    }
  }
  if (m.has_held_label_factor()) {
    o.held_label_factor =
        checked_real(loc, f + "held_label_factor", m.held_label_factor(), 0, 1e3, true, false);
  }
  if (!o.enabled() && (m.has_expert_episodes() || m.has_loss_coef() || m.has_ppo_coef() ||
                       m.has_held_label_factor())) {
    loc.fail(f + "expert",
             "set imitation.expert (\"pibt\" or \"pp\") to use the other imitation fields");
  }
  // Expert-driven steps are not the policy's own: PPO's ratio would be wrong on them.
  if (o.ppo_coef > 0 && o.expert_episodes > 0) {
    loc.fail(f + "ppo_coef",
             "must be 0 when imitation.expert_episodes is above 0 (PPO needs "
             "on-policy steps), got " +
                 config_number(o.ppo_coef));
  }
}

}  // namespace gp
