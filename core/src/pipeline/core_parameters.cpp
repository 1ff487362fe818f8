#include "tankside/core/pipeline/core_parameters.h"

#include "tankside/core/features/feature_parameters.h"
#include "tankside/core/laser/laser_parameters.h"
#include "tankside/core/logging/log_parameters.h"
#include "tankside/core/sim/sim_parameters.h"
#include "tankside/core/slam/slam_parameters.h"
#include "tankside/core/vo/vo_parameters.h"

namespace tankside::core {

void defineCoreParameters(ParameterRegistry& registry) {
  defineLogParameters(registry);
  defineSimParameters(registry);
  defineSlamParameters(registry);
  defineFeatureParameters(registry);
  defineLaserParameters(registry);
  defineVoParameters(registry);
}

}  // namespace tankside::core
