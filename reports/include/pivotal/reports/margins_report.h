// summary.json, margins.csv and report.html of `pivotal margins`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/report.h"

namespace pivotal::reports {

nlohmann::json margins_summary(const models::Scenario& scenario, const analysis::MarginsSummary& m,
                               const nlohmann::json& inputs, double wall_s);

/// margins.csv: t ps_x ps_y margin_m support (SPEC.md), then the other series.
std::string margins_csv(const analysis::MarginsSummary& m);

/// `trace`, when given, adds the 3D replay and the phase bands (reports/web/DATA.md).
Page margins_page(const models::Scenario& scenario, const analysis::MarginsSummary& m, const nlohmann::json& summary,
                  const models::Trace* trace = nullptr);

}  // namespace pivotal::reports
