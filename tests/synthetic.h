// Synthetic logs with known truth, for tests and benchmarks: the planner's object motion
// with the hand forces that hold it in quasi-static equilibrium on its pivot vertex, the
// robot's CoM placed so that its balancing point sits at the middle of its soles (the
// paper's balance control), optional sensor noise, spikes and a force plate.
//
// Hand forces: f_R = F n + l + d, f_L = -F n + l - d (n the right face's inward normal,
// F the grip). The grip cancels in both balances; l (shared) and d (differential) are
// the minimum-norm solution of the moment balance about the vertex,
//   (p_R + p_L - 2 v) x l + (p_R - p_L) x d = -(p_g - v) x M g,
// and the floor takes the rest: f_o = -(2 l + M g). On a face, the hands only grip.
#pragma once

#include <cmath>
#include <cstdint>

#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::testing {

struct SyntheticOptions {
  double grip_N = 25.0;               // F
  double robot_com_height_m = 0.70;   // HRP-2-class CoM height when standing
  double force_noise_N = 0.0;         // Gaussian, per component of each logged force
  double spike_fraction = 0.0;        // share of hand-force samples hit by a spike
  double spike_min_N = 15.0, spike_max_N = 40.0;  // spike magnitude, random direction
  bool floor_force = false;           // log fo_* (a force plate)
  bool zmp = false;                   // log zmp_* (= p_s, quasi-static)
  std::uint64_t seed = 1;
  // Truth for the object, when it differs from the scenario's nominal values.
  double true_mass_kg = -1.0;                          // < 0: the scenario's
  Eigen::Vector3d true_com_O = Eigen::Vector3d::Constant(std::nan(""));  // NaN: the scenario's
  // Constant sensor biases added to the logged hand forces (right, left).
  Eigen::Vector3d bias_right_N = Eigen::Vector3d::Zero(), bias_left_N = Eigen::Vector3d::Zero();
  // Couples the palms exert besides their forces (object frame, N m), in the true
  // equilibrium; logged as rh_t*, lh_t* (world) when log_couples: a robot with 6-axis wrist
  // sensors logs them, and without them identify leaves out the moment about the palms'
  // normals (a palm's torsion is unknown), a cost the tests of that case measure.
  Eigen::Vector3d couple_right_O = Eigen::Vector3d::Zero(), couple_left_O = Eigen::Vector3d::Zero();
  bool log_couples = true;
  // A rounded corner: on a single vertex the floor's reaction acts this far from the
  // geometric vertex (world, horizontal); logged as vtx_* when log_contact_point.
  Eigen::Vector2d contact_offset_W = Eigen::Vector2d::Zero();
  bool log_contact_point = false;
  // Newton-Euler: the hands (or, on a face, the floor) also supply the object's inertial
  // wrench, d/dt of its momentum about the vertex: J_c alpha + w x J_c w + (p_g - v) x M a_g,
  // and the floor M a_g. Rates by central differences of the exact planner pose (5 ms:
  // errors ~1e-5 of the rates). J_c: the uniform box of the scenario's size with the true
  // mass (what identify assumes). false: quasi-static, as the planner's motion were slow.
  bool dynamics = false;
};

models::Trace synthetic_trace(const models::Scenario& scenario, const models::Plan& plan, const SyntheticOptions& options);

/// The scenario's own pivot sequence (the paper's by default) planned and logged as
/// synthetic_trace logs it: the tests' shared "paper log".
models::Trace paper_log(const SyntheticOptions& options = {}, const models::Scenario& scenario = models::paper_scenario());

/// Appends the rows of `more` (the same columns) to `log`, its times shifted to begin
/// gap_s after log's last: a longer log of several runs (an empty `log` takes them as they are).
void append_later(models::Trace& log, const models::Trace& more, double gap_s);
/// `copies` copies of `tile`, each gap_s after the previous one's end.
models::Trace tiled(const models::Trace& tile, int copies, double gap_s = 10.0);

}  // namespace pivotal::testing
