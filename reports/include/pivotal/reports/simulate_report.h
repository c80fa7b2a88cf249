// summary.json and report.html of `pivotal simulate`.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/check.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "pivotal/sim/simulation.h"
#include "pivotal/reports/report.h"

namespace pivotal::reports {

/// What a simulated run amounts to, from its trace (m: the margins of that trace).
struct SimulateFigures {
  Eigen::Vector2d displacement_m = Eigen::Vector2d::Zero();          // object CoM on the floor, end - start
  Eigen::Vector2d planned_displacement_m = Eigen::Vector2d::Zero();
  std::array<double, 2> grip_mean_N{}, grip_min_N{}, grip_max_N{};  // right, left; over the tracked sequence
  double waist_shift_m = 0.0;  // largest horizontal waist excursion from where it was at the sequence start
  // The pivot vertex on the floor: how far it moved during its step (the plan keeps it
  // fixed; more is slip), the worst step, and when.
  double max_vertex_slip_m = 0.0;
  int slip_step = 0;
  double t_max_slip_s = 0.0;
  std::vector<Check> checks;
};

// Tolerances of the checks, each with its reason:
// The plan assumes rigid, non-slipping contacts; the paper's own simulation moved the box
// 0.073 m where this plan says 0.091 m (2 cm): a tracked run within 3 cm ends where intended.
inline constexpr double kDisplacementTolerance_m = 0.03;
// The object "does not slip": its pivot vertex stays within 1 mm of where its step found
// it (the corner spheres' rolling moves it by under 0.1 mm over 5 degrees).
inline constexpr double kMaxVertexSlip_m = 0.001;
// A hand whose normal force falls below this has let go of its face.
inline constexpr double kMinGrip_N = 1.0;

SimulateFigures simulate_figures(const models::Scenario& scenario, const models::Plan& plan,
                                 const sim::SimulationResult& result, const analysis::MarginsSummary& m);

nlohmann::json simulate_summary(const models::Scenario& scenario, const sim::SimulationResult& result,
                                const analysis::MarginsSummary& m, const SimulateFigures& f, const nlohmann::json& inputs,
                                double wall_s);

/// The simulation's figures and time series, then the margins view of its trace.
Page simulate_page(const models::Scenario& scenario, const sim::SimulationResult& result,
                   const analysis::MarginsSummary& m, const SimulateFigures& f, const nlohmann::json& summary);

}  // namespace pivotal::reports
