// The simulation alone (find_package(pivotal COMPONENTS sim)): Simbody and the CVODE shim,
// no geometry kernel, no Ceres. The paper's box released 1 mm above the floor: over the
// last 0.2 s of 1.5 s the floor carries its weight, M g (tests/sim_box_test.cpp's scene).
#include <cmath>
#include <cstdio>

#include "pivotal/models/scenario.h"
#include "pivotal/sim/simulation.h"

int main() {
  const auto& sc = pivotal::models::paper_scenario();
  pivotal::sim::BoxSceneOptions o;
  o.box = sc.object;
  o.material = sc.simulation.box_floor;
  o.material.friction = sc.floor.friction;
  o.p_WO = {0.45, 0.0, 0.001};
  o.duration_s = 1.5;
  const auto samples = pivotal::sim::simulate_box(o);
  const double weight_N = sc.object.mass_kg * 9.80665;
  double fz = 0.0;
  int n = 0;
  for (const auto& s : samples)
    if (s.t_s >= o.duration_s - 0.2) fz += s.floor_force_W.z(), ++n;
  fz = n > 0 ? fz / n : 0.0;
  constexpr double kSettled = 0.005;  // the landing's oscillation has died out (sim_box_test's acceptance)
  const bool ok = std::abs(fz - weight_N) < kSettled * weight_N;
  std::printf("sim consumer: floor force %.3f N on a %.3f N box, %s\n", fz, weight_N, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
