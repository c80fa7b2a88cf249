#include "pivotal/mechanics/balance.h"

#include <limits>

namespace pivotal::mechanics {

BalancePoint dynamic_balancing_point(const Eigen::Vector3d& p_WCom, const Eigen::Vector3d& a_WCom, double robot_mass_kg,
                                     std::span<const HandForce> hands, double g) {
  return dynamic_balancing_point(p_WCom, a_WCom, Eigen::Vector3d::Zero(), robot_mass_kg, hands, g);
}

BalancePoint dynamic_balancing_point(const Eigen::Vector3d& p_WCom, const Eigen::Vector3d& a_WCom,
                                     const Eigen::Vector3d& Ldot_W, double robot_mass_kg, std::span<const HandForce> hands,
                                     double g) {
  const double Wz = robot_mass_kg * (g + a_WCom.z());
  // (Ldot = 0 adds exact zeros: the static point stays bit for bit the sums it was.)
  double num_x = Wz * p_WCom.x() - robot_mass_kg * p_WCom.z() * a_WCom.x() - Ldot_W.y();
  double num_y = Wz * p_WCom.y() - robot_mass_kg * p_WCom.z() * a_WCom.y() + Ldot_W.x();
  double den = Wz;
  for (const auto& h : hands) {
    num_x += -h.p_W.z() * h.f_W.x() + h.p_W.x() * h.f_W.z();
    num_y += -h.p_W.z() * h.f_W.y() + h.p_W.y() * h.f_W.z();
    den += h.f_W.z();
  }
  BalancePoint b;
  b.foot_normal_N = den;
  if (!(den > 0.0)) return b;
  b.p_W = {num_x / den, num_y / den};
  b.valid = true;
  return b;
}

BalancePoint static_balancing_point(const Eigen::Vector3d& p_WCom, double robot_mass_kg,
                                    std::span<const HandForce> hands, double g) {
  // The dynamic point without acceleration: the same sums, bit for bit (the acceleration
  // terms add exact zeros).
  return dynamic_balancing_point(p_WCom, Eigen::Vector3d::Zero(), robot_mass_kg, hands, g);
}

BalancePoint static_balancing_point_as_printed(const Eigen::Vector3d& p_WCom, double robot_mass_kg,
                                               std::span<const HandForce> hands, double g) {
  // x_s - x = -sum [ z f^x + (x_i - x_s) f^z ] / (M_R g)
  //   => x_s (M_R g - sum f^z) = M_R g x - sum z f^x - sum x_i f^z
  const double W = robot_mass_kg * g;
  double num_x = W * p_WCom.x(), num_y = W * p_WCom.y(), den = W;
  for (const auto& h : hands) {
    num_x -= h.p_W.z() * h.f_W.x() + h.p_W.x() * h.f_W.z();
    num_y -= h.p_W.z() * h.f_W.y() + h.p_W.y() * h.f_W.z();
    den -= h.f_W.z();
  }
  BalancePoint b;
  b.foot_normal_N = W + [&] { double s = 0; for (const auto& h : hands) s += h.f_W.z(); return s; }();
  if (den == 0.0) return b;
  b.p_W = {num_x / den, num_y / den};
  b.valid = b.foot_normal_N > 0.0;
  return b;
}

}  // namespace pivotal::mechanics
