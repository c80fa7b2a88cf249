// summary.json and report.html of `pivotal simulate`.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/simulate_checks.h"
#include "pivotal/models/check.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/simulation_record.h"
#include "pivotal/reports/report.h"

namespace pivotal::reports {

/// summary.json "paper": the paper's figures beside the run's, each with its definition.
nlohmann::json paper_block(const analysis::PaperFigures& figures, bool balance_in_loop,
                           const analysis::SteppingFigures& stepping = {});
/// summary.json "stepping": the robot's foot steps as the trace shows them (null when it did not step).
nlohmann::json stepping_block(const analysis::SteppingFigures& stepping);

nlohmann::json simulate_summary(const models::Scenario& scenario, const models::SimulationResult& result,
                                const analysis::MarginsSummary& m, const analysis::SimulateFigures& f, const nlohmann::json& inputs,
                                double wall_s);

/// The simulation's figures and time series, then the margins view of its trace; `plan`
/// is the one the simulation tracked (its steps are bands on the time axes).
Page simulate_page(const models::Scenario& scenario, const models::Plan& plan, const models::SimulationResult& result,
                   const analysis::MarginsSummary& m, const analysis::SimulateFigures& f, const nlohmann::json& summary);

}  // namespace pivotal::reports
