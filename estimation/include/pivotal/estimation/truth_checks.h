// The identification of a simulated object against what was simulated (the simulated
// log's ground truth): `pivotal run`'s identify-stage checks, computed here and rendered
// by reports/.
#pragma once

#include <vector>

#include "pivotal/estimation/identify.h"
#include "pivotal/models/check.h"
#include "pivotal/models/scenario.h"

namespace pivotal::estimation {

// The issue-4 tolerances: mass within 3 %, CoM within 1 cm horizontally and 2 cm
// vertically (what a pivoting controller needs to place the grasp and the balance).
inline constexpr double kIdentifyMassShare = 0.03;
inline constexpr double kIdentifyComHorizontal_m = 0.01;
inline constexpr double kIdentifyComVertical_m = 0.02;

/// Mass and CoM of `identified` against `truth`. A quantity the log could not determine is
/// a failed check (the run's job is to identify the simulated object).
std::vector<Check> identify_against_truth(const IdentifySummary& identified, const models::BoxObject& truth);

}  // namespace pivotal::estimation
