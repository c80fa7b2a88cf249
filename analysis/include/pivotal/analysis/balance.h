// The static and dynamic balancing points (paper eqs. 4-5, derived; the derivation and
// the printed form's difference are in pivotal/mechanics/balance.h, their one home, which
// the controllers share). The analysis names them in its own namespace.
#pragma once

#include "pivotal/mechanics/balance.h"

namespace pivotal::analysis {

using mechanics::BalancePoint;
using mechanics::dynamic_balancing_point;
using mechanics::HandForce;
using mechanics::static_balancing_point;
using mechanics::static_balancing_point_as_printed;

}  // namespace pivotal::analysis
