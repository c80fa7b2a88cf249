// The contact model on a box alone: closed forms of statics and Coulomb friction.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "pivotal/models/constants.h"
#include "pivotal/sim/simulation.h"

namespace pivotal::models {
namespace {
using namespace pivotal::sim;  // the simulation under test

// Box-floor material (defaults argued in models/contact.md): 0.4 mm static penetration
// per corner for the 3 kg box, restitution ~0.3, bristle deflection below 0.1 mm.
ContactMaterial box_floor() {
  ContactMaterial m;
  m.stiffness_N_per_m1_5 = 1e6;
  m.dissipation_s_per_m = 1.0;
  m.friction = 0.8;
  m.tangential_stiffness_N_per_m = 1e5;
  m.tangential_damping_Ns_per_m = 300.0;
  return m;
}

BoxSceneOptions paper_box() {
  BoxSceneOptions o;
  o.box = paper_scenario().object;
  o.material = box_floor();
  return o;
}

TEST(SimBox, ComesToRestWithTheFloorCarryingItsWeight) {
  BoxSceneOptions o = paper_box();
  o.p_WO = {0, 0, 0.001};  // released 1 mm above the floor
  o.duration_s = 1.5;
  const auto samples = simulate_box(o);
  const double Mg = o.box.mass_kg * kStandardGravity_mps2;
  // Average over the last 0.2 s (the contact's own oscillation has died out by then).
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& s : samples)
    if (s.t_s >= o.duration_s - 0.2) f += s.floor_force_W, ++n;
  f /= n;
  constexpr double kWeightTolerance = 0.005;  // acceptance: within 0.5 %
  EXPECT_NEAR(f.z(), Mg, kWeightTolerance * Mg);
  EXPECT_NEAR(f.head<2>().norm(), 0.0, 1e-3 * Mg);
  EXPECT_LT(samples.back().v_WO.norm(), 1e-3);
  EXPECT_NEAR(samples.back().p_WO.z(), -0.0004, 0.0002);  // ~0.4 mm into the floor, by the stiffness
}

double tilt_deg(const BoxSceneSample& s) { return std::acos(std::min(1.0, s.R_WO(2, 2))) * 180.0 / M_PI; }

TEST(SimBox, TippedOntoAVertexAndReleasedFallsBack) {
  // Stand it on its near-right vertex, tilted 5 degrees about a1 = (3, -1, 0) like the
  // paper's first incline, and let go. With nothing holding it, gravity brings it back
  // at once (no glue): its CoM is over the footprint. A slender block then rocks on its
  // edges, losing a little at each impact (Housner's rocking restitution for this
  // 0.2 x 1.2 m section is ~0.92), so the test asks for a decaying rocking.
  BoxSceneOptions o = paper_box();
  const Eigen::Vector3d v_O = vertex_position_O(o.box, Vertex::NearRight);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(3, -1, 0).normalized()).toRotationMatrix();
  o.R_WO = R;
  o.p_WO = v_O - R * v_O;  // the vertex stays where it was, on the floor
  o.duration_s = 8.0;
  const auto samples = simulate_box(o);
  const auto max_tilt = [&](double t0, double t1) {
    double m = 0;
    for (const auto& s : samples)
      if (s.t_s >= t0 && s.t_s <= t1) m = std::max(m, tilt_deg(s));
    return m;
  };
  double first_below_2deg = 1e9;
  for (const auto& s : samples)
    if (tilt_deg(s) < 2.0) {
      first_below_2deg = s.t_s;
      break;
    }
  EXPECT_LT(first_below_2deg, 0.35);              // falls, as a free topple of ~0.3 s
  EXPECT_LT(max_tilt(6.0, 8.0), 0.5 * max_tilt(0.3, 2.0));  // the rocking decays
  EXPECT_LT(max_tilt(7.0, 8.0), 1.0);
}

TEST(SimBox, PushedBelowMuMgItDoesNotSlideAboveItDoes) {
  // A low crate (0.4 x 0.4 x 0.2 m, 3 kg) pushed along +x at its CoM height, from rest
  // after settling. (The paper's tall box would pitch over while sliding: its friction
  // acts 0.6 m below the CoM on a 0.2 m base.)
  const double mu = box_floor().friction;
  for (const double fraction : {0.7, 1.3}) {
    BoxSceneOptions o = paper_box();
    o.box.size_m = {0.4, 0.4, 0.2};
    o.box.p_OOcm_O = {0, 0, 0.1};
    o.p_WO = {0, 0, -0.0004};
    const double Mg = o.box.mass_kg * kStandardGravity_mps2;
    o.push_N = {fraction * mu * Mg, 0, 0};
    o.push_point_O = {0, 0, 0.1};
    o.push_start_s = 0.3;
    o.duration_s = 1.3;
    const auto samples = simulate_box(o);
    const double moved = samples.back().p_WO.x() - samples.front().p_WO.x();
    if (fraction < 1.0) {
      // Sticks: only the bristles deflect, F / (4 k_t) ~ 0.04 mm.
      EXPECT_LT(std::abs(moved), 1e-4) << "moved " << moved;
    } else {
      // Slides: a = (F - mu M g) / M for 1 s from rest, x = a t^2 / 2. Tolerance 5 %:
      // the bristles take up a few tenths of a millimetre before sliding, and the
      // friction saturates between control ticks rather than continuously.
      const double a = (fraction - 1.0) * mu * kStandardGravity_mps2;
      EXPECT_NEAR(moved, 0.5 * a, 0.05 * 0.5 * a) << "moved " << moved;
      EXPECT_LT(tilt_deg(samples.back()), 0.5);
    }
  }
}

}  // namespace
}  // namespace pivotal::models
