// The eval section: how many episodes `graphprox eval` runs, and their seed.
#include "config/sections.h"

#include "config/field_checks.h"

namespace gp {

void load_eval_section(RunSetup& s, const FieldLocator& loc) {
  const proto::EvalConfig& e = s.config.eval();
  if (e.has_episodes()) s.eval_episodes = checked_uint(loc, "eval.episodes", e.episodes());
  if (e.has_seed()) s.eval_seed = e.seed();
}

}  // namespace gp
