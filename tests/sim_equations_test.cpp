// The equations of motion Pivotal evaluates itself, against Simbody's realisation of the
// same system in the same state (its articulated-body forward dynamics with JointServo's
// torques, the Motions' prescribed accelerations and ContactForce's forces: a second
// algorithm): the high-gain plant's reduced equations that dopri5 integrates
// (sim/src/reduced_dynamics.h) and the torque-servo plant's that CVODE integrates
// (sim/src/servo_dynamics.h). The state has every term at work: the base and the box
// moving and turning, the joints mid-quintic (speed and acceleration) and, on the
// torque-servo plant, off their references (the servos' PD and gravity feed-forward), the
// soles on the floor, the box on its corners, a palm in its side, and the bristles
// deflected (anchors set, then things moved): sticking and sliding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>

#include "reduced_dynamics.h"
#include "servo_dynamics.h"
#include "world.h"

namespace pivotal::sim {
namespace {

using namespace SimTK;

// Rounding: accelerations up to ~1e4 (light distal links under servo torques of tens of
// N m), sums of ~100 terms and a 36 x 36 factorisation against Simbody's recursion, each
// ~1e2 eps relative, amplified by the mass matrix's spread (light fingers on a 58 kg
// robot): 1e-11 relative to 1 + |ydot| (measured 2026-12-20: reduced at most 9.3e-14, the
// largest |ydot| 156; torque-servo at most 8.1e-13, the largest 4.9e4: 12x below).
constexpr double kRelative = 1e-11;
constexpr double kPeriod_s = 0.005;
constexpr const char* kClampedJoint = "RARM_JOINT3";
constexpr double kClampedError_rad = -0.05;

// Where the reference is at the state: 0.4 periods into its quintic, or 1.3 periods on
// (past the period: moving on at the commanded speed).
struct SceneCase {
  const char* name;
  bool prescribed, with_box;
  double at_s;
};
void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

struct ContactScene {
  Scenario sc = paper_scenario();
  bool with_box;
  World w;
  State s;
  explicit ContactScene(const SceneCase& c)
      : with_box(c.with_box), w(builtin_robot(), sc, options(sc, c.prescribed, c.with_box)), s(w.system.getDefaultState()) {
    // The joints move from pose a towards pose b (0.4 periods into the quintic: speeds to
    // ~0.2 rad/s, accelerations to ~1e2 rad/s^2); the legs straight and still, so that the
    // soles lie flat on the floor with their bristles within their cones. On the
    // torque-servo plant the joints are off the reference by up to 10 mrad, the right
    // elbow by 50 mrad: its servo's 300 N m against its 60 N m limit (the clamp at work).
    std::vector<double> qa(w.joint_link.size()), qb(qa.size()), q(qa.size());
    std::vector<bool> leg(qa.size());
    for (std::size_t j = 0; j < qa.size(); ++j) {
      leg[j] = w.robot.links[static_cast<std::size_t>(w.joint_link[j])].joint.find("LEG") != std::string::npos;
      qa[j] = leg[j] ? 0.0 : 0.05 * std::sin(1.0 + j);
      qb[j] = leg[j] ? 0.0 : qa[j] + 0.0005 * std::cos(2.0 * j);
      q[j] = qa[j] + (leg[j] ? 1e-4 : 0.01) * std::sin(3.0 * j);
      if (w.robot.links[static_cast<std::size_t>(w.joint_link[j])].joint == kClampedJoint) q[j] = qa[j] + kClampedError_rad;
    }
    w.servo->hold(qa);
    w.servo->command(0.0, qb, kPeriod_s);
    s.setTime(c.at_s);
    // The base: tilted a little, the soles' pads 1 mm into the floor (found from a first
    // placement); the box beside the right palm, its +y face 3 mm into the palm's pads.
    const Rotation R_base(BodyRotationSequence, 0.001, XAxis, -0.002, YAxis, 0.03, ZAxis);
    place_robot(Transform(R_base, Vec3(0, 0, 1.0)), q);
    if (with_box) w.set_box(s, Transform(Vec3(2, 0, 0)));
    w.system.realize(s, Stage::Position);
    double sole_z = Infinity;
    for (const FloorPoint& p : w.contact->floor_points())
      if (p.group != kBoxFloor)
        sole_z = std::min(sole_z, (w.matter.getMobilizedBody(p.body).getBodyTransform(s) * p.station_B)[2] - p.radius);
    place_robot(Transform(R_base, Vec3(0, 0, 1.0 - sole_z - 0.001)), q);
    w.system.realize(s, Stage::Position);
    if (with_box) {
      const BoxPoint& pad = w.contact->box_points().front();
      const Vec3 p = w.matter.getMobilizedBody(pad.body).getBodyTransform(s) * pad.station_B;
      w.set_box(s, Transform(Vec3(p[0], p[1] - sc.object.size_m.y() / 2 - pad.radius + 0.003, -0.001)));
    }
    // Speeds: the base slowly (its soles stick), the box faster, the free joints at up to
    // 0.05 rad/s (the prescribed ones at their references' speeds).
    Vector& u = s.updU();
    for (int i = 0; i < u.size(); ++i) u[i] = 0.05 * std::sin(0.7 * i + 0.3);
    const MobilizedBody& base = w.matter.getMobilizedBody(w.base);
    for (int k = 0; k < 6; ++k) base.setOneU(s, k, 0.002 * std::cos(1.0 + k));
    for (std::size_t j = 0; j < qa.size(); ++j)
      if (leg[j]) w.matter.getMobilizedBody(w.link_body[static_cast<std::size_t>(w.joint_link[j])]).setOneU(s, 0, 0.0);
    prescribe();
    w.system.realize(s, Stage::Velocity);
    // Anchors where the contacts are now, then the base 0.1 mm on (its soles' bristles
    // within their cones) and the box 1 mm (beyond theirs).
    w.contact->update_anchors(s);
    Transform Xb = base.getBodyTransform(s);
    Xb.updP()[0] += 1e-4;
    if (with_box) {
      Transform Xo = w.matter.getMobilizedBody(w.box).getBodyTransform(s);
      Xo.updP() += Vec3(0.001, -0.0005, 0);
      w.set_box(s, Xo);
    }
    base.setQToFitTransform(s, Xb);
    prescribe();
    w.system.realize(s, Stage::Acceleration);
  }
  static WorldOptions options(const Scenario& sc, bool prescribed, bool with_box) {
    WorldOptions wo;
    wo.prescribed_joints = prescribed;
    wo.with_box = with_box;
    wo.sole_floor = sc.simulation.sole_floor;
    wo.box_floor = sc.simulation.box_floor;
    wo.hand_box = sc.simulation.hand_box;
    wo.sole_floor.friction = wo.box_floor.friction = 0.8;
    wo.hand_box.friction = 1.0;
    return wo;
  }
  void place_robot(const Transform& X, const std::vector<double>& q) {
    w.set_robot(s, X, q);
    prescribe();
  }
  void prescribe() {  // the high-gain plant's joints at their references
    w.system.realize(s, Stage::Time);
    w.system.prescribeQ(s);
    w.system.realize(s, Stage::Position);
    w.system.prescribeU(s);
  }
  // Every kind of contact is at work, or the comparison says little.
  void expect_every_contact() const {
    int soles = 0, corners = 0, palm = 0, sliding = 0, sticking = 0;
    const auto floor = w.contact->read_floor(s);
    for (std::size_t i = 0; i < floor.size(); ++i)
      if (floor[i].in_contact)
        (w.contact->floor_points()[i].group == kBoxFloor ? corners : soles)++, (floor[i].sliding ? sliding : sticking)++;
    for (const ContactReading& r : w.contact->read_box(s))
      if (r.in_contact) ++palm, (r.sliding ? sliding : sticking)++;
    std::printf("contacts: %d sole pads, %d box corners, %d palm pads; %d sliding, %d sticking\n", soles, corners, palm,
                sliding, sticking);
    EXPECT_GE(soles, 4);
    EXPECT_GE(sticking, 1);
    if (!with_box) return;
    EXPECT_GE(corners, 2);
    EXPECT_GE(palm, 2);
    EXPECT_GE(sliding, 1);
  }
};

void expect_equal(const char* what, const std::vector<double>& got, const std::vector<double>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  double worst = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    worst = std::max(worst, std::abs(got[i] - expected[i]) / (1 + std::abs(expected[i])));
    largest = std::max(largest, std::abs(expected[i]));
    EXPECT_NEAR(got[i], expected[i], kRelative * (1 + std::abs(expected[i]))) << what << ": ydot[" << i << "]";
  }
  std::printf("%s against Simbody: largest |ydot| %.3g, worst relative difference %.3g\n", what, largest, worst);
}

class Equations : public ::testing::TestWithParam<SceneCase> {};

TEST_P(Equations, EqualSimbodysRealisation) {
  const SceneCase& sc = GetParam();
  ContactScene c(sc);
  c.expect_every_contact();
  std::vector<double> y, ydot, expected;
  if (sc.prescribed) {
    const ReducedDynamics rd(c.w);
    rd.read(c.s, y);
    for (MobilizedBodyIndex b : {c.w.base, c.w.box}) {  // Simbody's derivative of the same numbers
      if (!b.isValid()) continue;
      const MobilizedBody& mb = c.w.matter.getMobilizedBody(b);
      const Vector qd = mb.getQDotAsVector(c.s), ud = mb.getUDotAsVector(c.s);
      for (int k = 0; k < 7; ++k) expected.push_back(qd[k]);
      for (int k = 0; k < 6; ++k) expected.push_back(ud[k]);
    }
    ydot.resize(y.size());
    rd.derivative(sc.at_s, y.data(), ydot.data());
    expect_equal("high-gain reduced equations", ydot, expected);
    // Not vacuous: the robot's base accelerates (its contacts' and its joints' reaction).
    double base_accel = 0.0;
    for (int k = 7; k < 13; ++k) base_accel = std::max(base_accel, std::abs(expected[static_cast<std::size_t>(k)]));
    EXPECT_GT(base_accel, 0.1);
    return;
  }
  const ServoDynamics sd(c.w);
  ASSERT_EQ(sd.size(), c.s.getNY());
  y.resize(static_cast<std::size_t>(c.s.getNY()));
  ydot.resize(y.size());
  expected.resize(y.size());
  for (int i = 0; i < c.s.getNY(); ++i) {
    y[static_cast<std::size_t>(i)] = c.s.getY()[i];
    expected[static_cast<std::size_t>(i)] = c.s.getYDot()[i];
  }
  ASSERT_TRUE(sd.derivative(sc.at_s, y.data(), ydot.data()));
  expect_equal("torque-servo equations", ydot, expected);
  // Not vacuous: the elbow's servo is at its limit (its PD alone far beyond it).
  for (std::size_t j = 0; j < c.w.servo->joints().size(); ++j)
    if (c.w.robot.links[static_cast<std::size_t>(c.w.joint_link[j])].joint == kClampedJoint) {
      const JointServo::Joint& jt = c.w.servo->joints()[j];
      EXPECT_GT(jt.effort_Nm, 0.0);
      EXPECT_GT(jt.gains.kp_Nm_per_rad * std::abs(kClampedError_rad), 2 * jt.effort_Nm);
    }
  // A state the equations cannot evaluate is refused, not answered.
  y[0] = std::nan("");
  EXPECT_FALSE(sd.derivative(sc.at_s, y.data(), ydot.data()));
}

INSTANTIATE_TEST_SUITE_P(Plants, Equations,
                         ::testing::Values(SceneCase{"high_gain", true, true, 0.4 * kPeriod_s},
                                           SceneCase{"high_gain_past_the_period", true, true, 1.3 * kPeriod_s},
                                           SceneCase{"high_gain_without_box", true, false, 0.4 * kPeriod_s},
                                           SceneCase{"torque_servo", false, true, 0.4 * kPeriod_s},
                                           SceneCase{"torque_servo_past_the_period", false, true, 1.3 * kPeriod_s},
                                           SceneCase{"torque_servo_without_box", false, false, 0.4 * kPeriod_s}),
                         [](const ::testing::TestParamInfo<SceneCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace pivotal::sim
