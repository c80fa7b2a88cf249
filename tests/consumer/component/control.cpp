// The controllers alone (find_package(pivotal COMPONENTS control)): no geometry kernel, no
// simulator. The balance law's first step against its definition (control/balance.h) worked
// by hand: with the hand forces steady the feed-forward is the lever rule's shift D =
// p_s - x, and the integral has taken one period's error, so the CoM reference is
//   x_ref = c - D - (T / integral_s) (p_s - c).
#include <array>
#include <cmath>
#include <cstdio>

#include "pivotal/control/balance.h"

int main() {
  namespace ctl = pivotal::control;
  ctl::BalanceOptions o;
  o.robot_mass_kg = 50.0;
  o.period_s = 0.005;
  const ctl::BalanceLaw law0(o);
  ctl::BalanceLaw law(o);
  const Eigen::Vector3d com(0.02, 0.0, 0.8);
  const std::array<ctl::HandReading, 2> hands{ctl::HandReading{{0.5, -0.2, 1.0}, {0.0, 0.0, 10.0}},
                                              ctl::HandReading{{0.5, 0.2, 1.0}, {0.0, 0.0, 10.0}}};
  const Eigen::Vector2d c = Eigen::Vector2d::Zero();
  const Eigen::Vector2d ref = law.step(com, hands, c);
  const double g = 9.80665, W = o.robot_mass_kg * g;
  const double ps_x = (W * com.x() + 0.5 * 20.0) / (W + 20.0);
  const double expected = c.x() - (ps_x - com.x()) - (o.period_s / o.integral_s) * (ps_x - c.x());
  constexpr double kRoundOff_m = 1e-12;  // a handful of double operations on O(1) values
  const bool ok = std::abs(ref.x() - expected) < kRoundOff_m && std::abs(law0.balancing_point_of(com, hands).x() - ps_x) < kRoundOff_m;
  std::printf("control consumer: CoM reference x = %.6f m (expected %.6f), %s\n", ref.x(), expected, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
