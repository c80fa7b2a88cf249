// The report's 3D replay and time-axis bands (reports/web/DATA.md: data.replay,
// data.marks). Internal to pivotal::reports.
#pragma once

#include <nlohmann/json.hpp>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::reports {

// The replay is thinned to this rate: smooth to the eye, and a 30 s run with 30 joints
// stays a few hundred kB of page.
inline constexpr double kReplayRate_Hz = 25.0;
// Hand force arrows: this long per newton (25 N: 0.25 m, the box's width).
inline constexpr double kForceArrowScale_m_per_N = 0.01;

/// data.replay of a trace: the robot (when the trace has the base pose waist_q* and the
/// joint angles q_*), the box, the hands' points and forces, the soles, p_s and the CoP
/// (from `margins` when given), thinned to kReplayRate_Hz.
nlohmann::json replay_json(const models::Trace& trace, const models::Scenario& scenario, const analysis::MarginsSummary* margins);

/// Bands of the trace's phase column (approach, close, settle, sequence, hold, step):
/// [{"kind": "phase", "label", "t_start_s", "t_end_s"}]; empty without one.
nlohmann::json phase_marks(const models::Trace& trace);

}  // namespace pivotal::reports
