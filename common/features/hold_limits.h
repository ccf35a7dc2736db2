#pragma once
// The limits within which the PIBT expert's holds count as held (the flags
// FeatureSpec::hold_unsafe_goals reads), for the PibtStepper run beside a
// policy with those features: the actors' expert and LearnedController's.

#include "features/featuriser.h"
#include "planners/pibt.h"

namespace gp {

HoldLimits hold_limits(const FeatureSpec& spec);

}  // namespace gp
