// summary.json, validate.csv and report.html of `pivotal validate` (and the run's
// validate stage).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "pivotal/analysis/validate.h"
#include "pivotal/models/reference.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/report.h"

namespace pivotal::reports {

/// summary.json: the keys of every command, "reference" {kind, source, name} and
/// "comparison" (signals or figures, the shift, what was not compared and why).
nlohmann::json validate_summary(const models::Scenario& scenario, const models::Reference& reference,
                                const analysis::ValidateSummary& v, const nlohmann::json& inputs, double wall_s);

/// validate.csv: one row per compared signal (trace) or figure (figures).
std::string validate_csv(const analysis::ValidateSummary& v);

Page validate_page(const models::Scenario& scenario, const analysis::ValidateSummary& v, const nlohmann::json& summary);

}  // namespace pivotal::reports
