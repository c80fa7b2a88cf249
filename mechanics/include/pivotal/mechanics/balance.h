// The static balancing point p_s (paper eqs. 4-5): the point on the floor through which
// the robot's weight and the reactions of the hand forces pass, i.e. the centre of
// pressure of the foot forces when the robot does not accelerate.
//
// Derivation (robot in static equilibrium; f_i is the force the hand exerts ON the
// object, so the object pushes the robot with -f_i at p_i; the robot's weight M_R g
// acts at its CoM p; the feet's resultant acts at p_s on the floor with no horizontal
// moment about it). Horizontal moments about p_s vanish:
//   (x - x_s) M_R g + sum_i [ -z_i f_i^x + (x_i - x_s) f_i^z ] = 0
//   x_s = ( M_R g x - sum_i z_i f_i^x + sum_i x_i f_i^z ) / ( M_R g + sum_i f_i^z )
// and likewise for y with f^y. The denominator is the vertical foot reaction.
//
// The paper prints  x_s - x = -sum_i [ z_i f_i^x + (x_i - x_s) f_i^z ] / (M_R g):
// the f^z term has the opposite sign. With the paper's own convention (f_i applied to
// the object, reaction -f_i on the robot) a load carried by the hands in front of the
// robot (f^z > 0) must move p_s forward (lever rule); the printed form moves it back.
// We implement the derivation and report the printed form's difference.
#pragma once

#include <Eigen/Core>
#include <span>

#include "pivotal/models/constants.h"

namespace pivotal::mechanics {

struct HandForce {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // contact point, world
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  // force BY the hand ON the object, world
};

struct BalancePoint {
  Eigen::Vector2d p_W = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());  // on the floor
  double foot_normal_N = 0.0;  // vertical reaction the feet must provide
  bool valid = false;          // false when the feet would have to pull (normal <= 0)
};

/// p_s from the derivation above.
BalancePoint static_balancing_point(const Eigen::Vector3d& p_WCom, double robot_mass_kg,
                                    std::span<const HandForce> hands, double g = kStandardGravity_mps2);

/// The dynamic balancing point (the ZMP with the hand forces): the same balance with the
/// robot's CoM accelerating by a (world), its rate of angular momentum about the CoM
/// neglected (the point-mass model; the arms' and trunk's rotation is what it leaves out).
/// The robot's weight becomes M (g_vec - a), acting at the CoM:
///   x_z = ( M (g + a_z) x - M z a_x - sum_i z_i f_i^x + sum_i x_i f_i^z ) / ( M (g + a_z) + sum_i f_i^z )
/// and likewise for y. a = 0 is p_s; without hands it is the cart-table ZMP x - z a_x / (g + a_z).
BalancePoint dynamic_balancing_point(const Eigen::Vector3d& p_WCom, const Eigen::Vector3d& a_WCom, double robot_mass_kg,
                                     std::span<const HandForce> hands, double g = kStandardGravity_mps2);

/// The same with the rate of the robot's angular momentum about its CoM, Ldot (world),
/// which the point-mass model leaves out (the arms' swing, the trunk's rotation). From the
/// moment balance about the CoM, L' = (p - c) x F_feet + sum (p_i - c) x (-f_i) with no
/// horizontal moment at p, it enters as
///   x_z -= L'_y / F_z,   y_z += L'_x / F_z,   F_z = M (g + a_z) + sum f_i^z.
BalancePoint dynamic_balancing_point(const Eigen::Vector3d& p_WCom, const Eigen::Vector3d& a_WCom,
                                     const Eigen::Vector3d& Ldot_W, double robot_mass_kg, std::span<const HandForce> hands,
                                     double g = kStandardGravity_mps2);

/// The paper's eqs. (4)-(5) exactly as printed, solved for p_s (for comparison only).
BalancePoint static_balancing_point_as_printed(const Eigen::Vector3d& p_WCom, double robot_mass_kg,
                                               std::span<const HandForce> hands, double g = kStandardGravity_mps2);

}  // namespace pivotal::mechanics
