// The static balancing point through the installed analysis library, against the lever
// rule worked by hand: a 50 kg robot with its CoM at x = 0.1 m and one hand at x = 0.5 m
// carrying 10 N of an object's weight (it pushes the object up with 10 N) puts p_s at
//   (50 g 0.1 + 0.5 x 10) / (50 g + 10) = 0.107813... m   (g = 9.80665 m/s^2).
#include <cmath>
#include <cstdio>

#include "pivotal/analysis/balance.h"
#include "pivotal/analysis/margins.h"

int main() {
  constexpr double kM_kg = 50.0, kG = 9.80665;
  const pivotal::analysis::HandForce hand{{0.5, 0.0, 1.0}, {0.0, 0.0, 10.0}};
  const auto ps = pivotal::analysis::static_balancing_point({0.1, 0.02, 0.8}, kM_kg, {&hand, 1}, kG);
  const double expected = (kM_kg * kG * 0.1 + 0.5 * 10.0) / (kM_kg * kG + 10.0);
  // The margins entry point is linked too (its object pulls in CGAL's support polygons).
  const auto margins = &pivotal::analysis::compute_margins;
  constexpr double kRoundOff_m = 1e-12;  // a handful of double operations on O(1) values
  const bool ok = ps.valid && std::abs(ps.p_W.x() - expected) < kRoundOff_m && margins != nullptr;
  std::printf("analysis consumer: p_s x = %.6f m (expected %.6f), %s\n", ps.p_W.x(), expected, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
