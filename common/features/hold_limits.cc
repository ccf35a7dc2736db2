#include "features/hold_limits.h"

namespace gp {

HoldLimits hold_limits(const FeatureSpec& spec) {
  return {spec.hold_patience, spec.hold_protected_stall, spec.hold_release_in_the_way,
          spec.hold_release_when_trapped};
}

}  // namespace gp
