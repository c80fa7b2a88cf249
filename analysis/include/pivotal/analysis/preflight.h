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
// The grip's mode. With one hand on eq. (1) and its partner in position (the paper's), the
// partner is stiffer across its face than along it, so the weight's roll moment about a
// corner vertex is held by a net push of the two hands across the faces, which the floor's
// friction must hold: the hands' net force carries the whole moment, F = (m x r) / |r|^2
// (m the moment the hands must give about the vertex, r the palms' midpoint from it), and
// the floor's reaction (0, 0, W) - F. Measured on box_04 (5 kg, floor mu 0.5): a 13 N push,
// the floor at 0.39 of its normal force where the model says 0.51 at the peak. With both
// hands on eq. (1) the push goes (their normal forces both at the grip: 1-5 N measured) and
// the hands' vertical forces take the roll moment as a couple: the net force carries only
// the moment about the faces' normal's perpendicular in the faces' plane (m less its
// component along the object's x axis). Where the scenario names no impedance hand
// (grasp.impedance.hand, .both_hands), the mode is derived: both hands where the one-hand
// model puts the floor beyond max_floor_use of its friction, else the paper's one hand (the
// couple costs the palms' friction and holds the landings less stiffly: measured on the
// family, both hands on every box held 9 of 16, one hand 10). Measured: the boxes the
// one-hand model puts above 0.8 slid with one hand (04: 1.02, 06: 1.11, 08: 1.18) and the
// highest below held (02: 0.71); 04 and 06 held with both hands (0.53, 0.48 by the
// couple's model; 04 is refused for its landings, below).
//
// The landings. The closed loop asks more of the floor than these statics where the object
// comes back onto its face: the hands, on the plan, still turn it as it lands. Measured
// (2026-12-22, the default controllers, three of the family's boxes in sixteen runs on
// floors from 0.30 to 0.65, and the twelve one-hand boxes as they are): the floor's largest
// |R_t| / (mu R_n) over the sequence, always at a landing, is 1.78-2.03 times the couple's
// model with both hands on eq. (1) (the seven runs, on floors from 0.38, that stayed inside
// the cone), 0.96-1.16 times the push's with one. So the mode's model times landing_factor must be within the floor's friction;
// a task beyond it is refused with the friction it needs (the model's use goes as 1 / mu;
// factors 2.05 and 1.2, above the largest measured). With both hands: at 0.43-0.48 of the
// friction the boxes held; at 0.50 and 0.55-0.75 the floor reached its cone at a landing on
// every box, box_08 (0.67) sliding 3.4 mm; 0.51 and 0.53 held, at 0.999 and 0.94 of the cone
// (refused: the margin the factor keeps).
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
  // Both hands on eq. (1) where one would use more of the floor's friction than this (the
  // header: between the family's 0.71 that held and 1.02 that slid).
  double max_floor_use = 0.8;
  // The closed loop's landings over each mode's model of the floor's friction (the header).
  double landing_factor_one_hand = 1.2;
  double landing_factor_both_hands = 2.05;  // above the largest measured, 2.03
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
  // The grip's mode: both hands on eq. (1) or one; "scenario" or "derived", and why; the
  // largest share of the floor's friction each mode's model needs over the plan (the
  // header), and when.
  bool both_hands = false;
  std::string mode_source;
  std::string mode_why;
  double floor_use_one_hand = 0.0, floor_use_both_hands = 0.0;
  double t_floor_use_s = 0.0;             // where the one-hand model's is largest
  double t_floor_use_both_hands_s = 0.0;  // where the couple's is
  // The chosen mode's model times its landing factor: at most 1 or refused.
  double floor_landing_use = 0.0;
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

/// The share of the floor's friction mu the vertex's reaction uses when the hands' net force
/// carries the moment m (N m, about the vertex) from their midpoint r (m, from the vertex)
/// and the object weighs weight_N: |R_t| / (mu R_n), R = (0, 0, W) - (m x r) / |r|^2;
/// infinity when the floor would have to pull.
double floor_use(const Eigen::Vector3d& m, const Eigen::Vector3d& r, double weight_N, double mu);

/// Throws InputError ("preflight options") for invalid options.
Preflight preflight(const models::Scenario& scenario, const models::Plan& plan, const PreflightOptions& options = {});

/// The scenario with the preflight's grip in grasp.impedance.force_N and its mode in
/// grasp.impedance.both_hands (each unchanged when the scenario set it).
models::Scenario with_preflight_grip(models::Scenario scenario, const Preflight& preflight);

}  // namespace pivotal::analysis
