// The balancing point alone (find_package(pivotal COMPONENTS mechanics)), against the lever
// rule worked by hand: a 50 kg robot with its CoM at x = 0.1 m whose hands at x = 0.5 m
// carry 10 N of an object's weight each (each pushes 10 N up on it, so the object pushes
// 10 N down on each hand) puts p_s at (50 g 0.1 + 0.5 x 20) / (50 g + 20) m.
#include <array>
#include <cmath>
#include <cstdio>

#include "pivotal/mechanics/balance.h"

int main() {
  namespace mech = pivotal::mechanics;
  constexpr double kM_kg = 50.0, kG = 9.80665;
  const std::array<mech::HandForce, 2> hands{mech::HandForce{{0.5, -0.2, 1.0}, {0.0, 0.0, 10.0}},
                                             mech::HandForce{{0.5, 0.2, 1.0}, {0.0, 0.0, 10.0}}};
  const auto ps = mech::static_balancing_point({0.1, 0.0, 0.8}, kM_kg, hands, kG);
  const double expected = (kM_kg * kG * 0.1 + 0.5 * 20.0) / (kM_kg * kG + 20.0);
  constexpr double kRoundOff_m = 1e-12;  // a handful of double operations on O(1) values
  const bool ok = ps.valid && std::abs(ps.p_W.x() - expected) < kRoundOff_m && std::abs(ps.p_W.y()) < kRoundOff_m;
  std::printf("mechanics consumer: p_s x = %.6f m (expected %.6f), %s\n", ps.p_W.x(), expected, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
