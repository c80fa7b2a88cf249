// Static equilibrium of the object (paper eqs. 2-3) and friction at its contacts.
//
// Forces on the object: the hand forces f_i at p_i, gravity M g at the CoM p_g, and the
// floor reaction f_o at the floor contact. Eq. (2), f_o + sum f_i + M g = 0, is the
// force balance as printed. Eq. (3), sum p_i x f_i + p_g x M g = 0, leaves out the
// moment of f_o: it holds only when moments are taken about the point where f_o acts,
// the contact vertex v (and only for a point contact, which transmits no moment):
//     sum (p_i - v) x f_i + (p_g - v) x M g = 0.
// On an edge only the moment about the edge line must vanish; on a face none does
// (the reaction spreads over the face) and the balance instead fixes where the floor's
// centre of pressure is, which must lie in the footprint or the object tips.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "pivotal/analysis/balance.h"
#include "pivotal/analysis/contact.h"
#include <string>

#include "pivotal/models/scenario.h"

namespace pivotal::analysis {

struct StaticsOptions {
  ContactOptions contact;
  double gravity_mps2 = kStandardGravity_mps2;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct ObjectStatics {
  ContactState contact;
  Eigen::Vector3d f_floor_W = Eigen::Vector3d::Zero();  // logged, or implied by eq. (2)
  bool floor_logged = false;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();       // moment point: the vertex, the edge midpoint, the face centre
  double force_residual_N = std::numeric_limits<double>::quiet_NaN();   // |eq. 2|; only with a logged f_o
  double moment_residual_Nm = std::numeric_limits<double>::quiet_NaN(); // about the vertex / edge line; NaN on a face
  double weight_moment_Nm = std::numeric_limits<double>::quiet_NaN();   // the weight's alone, about the same; NaN on a face
  double printed_eq3_residual_Nm = std::numeric_limits<double>::quiet_NaN();  // eq. (3) as printed, about the world origin
  // Floor: margin to the friction cone, mu f_n - |f_t| (N; negative: the contact slides).
  double floor_normal_N = 0.0;
  double floor_friction_margin_N = std::numeric_limits<double>::quiet_NaN();
  // Face contact: the floor's implied centre of pressure and its margin in the footprint.
  Eigen::Vector2d floor_cop_W = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double tipping_margin_m = std::numeric_limits<double>::quiet_NaN();
  // Hands (right, left): grip normal force and margin mu f_n - |f_t| (N).
  std::array<double, 2> grip_normal_N{};
  std::array<double, 2> grip_friction_margin_N{};
};

/// Eq. (2), the object's force balance f_o + sum f_i + M g = 0: the force on the object of
/// all but the floor (the hands' and gravity's, world), whose negative is the floor's
/// reaction it implies; with a logged reaction, |f_o + that| is the balance's residual.
/// The one form of eq. (2) that object_statics and the margins without a pose use.
Eigen::Vector3d applied_force_W(double mass_kg, const std::array<HandForce, 2>& hands, double g = kStandardGravity_mps2);
/// The residual of eq. (2) with a logged floor reaction: |f_floor_W + applied_force_W|.
double force_balance_residual_N(const Eigen::Vector3d& f_floor_W, const Eigen::Vector3d& applied_W);

/// `hands` are {right, left}; `f_floor_W` the logged floor reaction, if any. Throws
/// InputError ("statics options") when the options are not valid.
ObjectStatics object_statics(const models::Scenario& scenario, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                             const std::array<HandForce, 2>& hands, const std::optional<Eigen::Vector3d>& f_floor_W,
                             const StaticsOptions& options = {});

/// Margin of a contact force to its friction cone: mu (f . n) - |f - (f . n) n|, n the
/// unit normal pointing into the body the force acts on.
double friction_margin(const Eigen::Vector3d& f, const Eigen::Vector3d& n, double mu);

/// Grip friction margins when the object's pose is unknown: the contact normal is taken
/// along the line from one hand to the other (the hands press opposite faces).
std::array<double, 2> grip_friction_margins_without_pose(const std::array<HandForce, 2>& hands, double mu,
                                                          std::array<double, 2>* normal_N = nullptr);

}  // namespace pivotal::analysis
