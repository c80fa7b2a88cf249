// summary.json and report.html of `pivotal plan` (and of `pivotal run` while only the
// planner is built).
#pragma once

#include <nlohmann/json.hpp>

#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/report.h"

namespace pivotal::reports {

// The paper's reported displacement of the object in x (Yoshida et al. 2006):
// "displaced by 0.073 m in the x direction" (simulation, Fig. 8) and "around 0.06 m"
// on HRP-2 (section "Experimental results").
inline constexpr double kPaperSimulatedDisplacementX_m = 0.073;
inline constexpr double kPaperHardwareDisplacementX_m = 0.06;

nlohmann::json plan_summary(const models::Scenario& scenario, const models::Plan& plan, const std::vector<Check>& checks,
                            const std::string& command,
                            double wall_s);

/// The page: `summary` is the finished summary.json content.
Page plan_page(const models::Scenario& scenario, const models::Plan& plan, const nlohmann::json& summary);

}  // namespace pivotal::reports
