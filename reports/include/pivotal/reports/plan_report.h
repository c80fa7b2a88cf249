// summary.json and report.html of `pivotal plan` (and of `pivotal run` while only the
// planner is built).
#pragma once

#include <nlohmann/json.hpp>

#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/report.h"

namespace pivotal::reports {

nlohmann::json plan_summary(const models::Scenario& scenario, const models::Plan& plan, const std::vector<Check>& checks,
                            const std::string& command,
                            double wall_s);

/// The page: `summary` is the finished summary.json content.
Page plan_page(const models::Scenario& scenario, const models::Plan& plan, const nlohmann::json& summary);

}  // namespace pivotal::reports
