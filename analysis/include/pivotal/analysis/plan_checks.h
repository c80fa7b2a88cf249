// The plan's feasibility verdicts (a well-formed sequence that cannot be carried out is a
// failed check naming the step, SPEC.md): per step, the pivot vertex on the floor at its
// start, no corner below the floor during it, after an incline the object on the named
// vertex alone; at the end, the object on its bottom face. From the figures the planner
// records (models::PlannedStep); tolerances kOnFloorTolerance_m, kLiftedTolerance_m
// (models/planner.h, with their reasons).
#pragma once

#include <vector>

#include "pivotal/models/check.h"
#include "pivotal/models/planner.h"

namespace pivotal::analysis {

std::vector<Check> plan_checks(const models::Plan& plan);

}  // namespace pivotal::analysis
