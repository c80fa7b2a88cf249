// The preflight: before anything is simulated (`plan`, `simulate`, `run`), whether the task
// can be done at all with the scenario's object, friction and grip, and the grip to use
// where the scenario does not set one. A task it refuses is refused with one sentence
// naming the figure and the capacity (exit 1, nothing simulated); a task it passes is one
// the controllers are expected to do.
//
// The grip. At each sample of the plan where the object stands on its pivot vertex alone
// (inclined: the floor's point contact holds no moment), the hands must supply the moment
// of its weight about the vertex, quasi-statically
//   (p_R - v) x f_R + (p_L - v) x f_L = -(p_g - v) x M g,
// three equations in six unknowns; the least-norm solution (the floor's vertex takes the
// net force, within its friction) is the palm forces of a perfectly even distribution, and
// the squeeze that, added along both normals, puts each inside its cone, |t_h| <=
// mu_p (n_h . f_h + squeeze), is the least grip any controller could hold the object with.
// The controllers do not distribute the forces that well: measured on the paper task and
// the family (2026-12-22), the palms reached their cones with grips up to 2.4 times that
// need (a 10 kg box at 25 N: 1.3 times; 12 kg at mu_p 0.6 and 88 N: 2.35) and at 3 times
// on a 5 kg box while closing, and held from 2.6 times (mu_p 0.5 at 25 N: 3.2; 10 kg at
// 57 N: 3.0; the family's boxes at 4). So the grip must be at least grip_safety_factor = 4
// times the need (below mu_p 0.5 no factor sufficed: min_palm_friction). The plan's
// accelerations are left out (its quintic steps reach ~0.1 m/s^2 at the CoM: 1 % of g).
// Where the scenario sets grasp.impedance.force_N that is the grip: below the need it is
// refused (no controller could hold the object), below four times the need it runs with a
// warning (the controllers were measured to need that); where the scenario sets none, the
// grip is four times the need, at least the paper's 25 N. A grip over max_grip_N is refused.
//
// The grip loop. Eq. (1)'s hand settles on its face only while the face is softer than
// the loop's stiffness limit (mechanics/grip_loop.h): the palm's contact stiffness at the
// grip force (the scenario's hand-box Hunt-Crossley contact, linearised) must be below it;
// gains that cannot settle are refused with both figures.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pivotal/models/check.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"

namespace pivotal::analysis {

struct PreflightOptions {
  // The grip over the least-norm need (the header: the controllers' distribution measured).
  double grip_safety_factor = 4.0;
  double min_grip_N = 25.0;   // the paper's f_d: the least grip the derived one takes
  // The most a hand of an HRP-2-class robot squeezes: HRP-2's arms hold 2-3 kg each at full
  // reach and its wrists' sensors are rated 200 N; 150 N leaves the arms' servos in their
  // linear range at the grasp posture (the scenario loader accepts up to 2000 N as a
  // value, not a robot's grip).
  double max_grip_N = 150.0;
  // The least palm friction the controllers are built for: measured 2026-12-22, at mu_p 0.5
  // the paper task holds every check at 25 N, at 0.3 both palms reach their cones whatever
  // the grip (25 N, 33 N, 44 N: 2.3, 3 and 4 times the need): the position-controlled hand's
  // tangential pushes do not shrink with the grip.
  double min_palm_friction = 0.5;
  // A vertex "alone on the floor": the other bottom vertices above it by more than this.
  double lifted_m = 1.0e-3;
  std::string validate() const;
};

struct Preflight {
  bool feasible = true;
  std::string headline;  // the refusal in one sentence; empty when feasible
  std::vector<Check> checks;
  // The grip: the squeeze each palm needs (N) and where in the plan it is largest, the
  // grip chosen, where it came from ("scenario" or "derived") and why.
  double required_squeeze_N = 0.0;
  double t_required_s = 0.0;
  std::size_t vertex_samples = 0;  // plan samples on the pivot vertex alone
  double grip_N = 0.0;
  std::string grip_source;
  std::string grip_why;
  std::vector<std::string> warnings;  // for the user (a grip under the controllers' margin)
  // The grip loop: the palm's stiffness at the grip, the loop's limit, its spectral radius
  // there (the impedance hand's; none when no hand is on eq. 1).
  double palm_stiffness_N_per_m = 0.0;
  double grip_loop_stiffness_limit_N_per_m = 0.0;
  double grip_loop_radius = 0.0;
};

/// The squeeze each palm needs at one instant (the header's least-norm palm forces): r_R,
/// r_L the palm points and r_g the object's CoM from the pivot vertex, n_R, n_L the faces'
/// normals, the object's weight, the palms' friction. 0 when the least-norm forces sit
/// inside the cones unsqueezed.
double least_norm_squeeze_N(const Eigen::Vector3d& r_R, const Eigen::Vector3d& r_L, const Eigen::Vector3d& r_g,
                            const Eigen::Vector3d& n_R, const Eigen::Vector3d& n_L, double weight_N, double mu);

/// Throws InputError ("preflight options") for invalid options.
Preflight preflight(const models::Scenario& scenario, const models::Plan& plan, const PreflightOptions& options = {});

/// The scenario with the preflight's grip in grasp.impedance.force_N (unchanged when the
/// scenario set it).
models::Scenario with_preflight_grip(models::Scenario scenario, const Preflight& preflight);

}  // namespace pivotal::analysis
