// The torque-servo plant's equations in Eigen (sim/src/servo_dynamics.h), which CVODE
// integrates, against Simbody's realisation of the same system in the same state (its
// articulated-body forward dynamics, JointServo's torques and ContactForce's forces: a
// second algorithm), with every term at work: the base and the box moving and turning,
// every joint off its reference and moving (the servos' PD and gravity feed-forward),
// the soles on the floor, the box on its corners, a palm in
// its side, bristles sticking and sliding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "servo_dynamics.h"
#include "world.h"

namespace pivotal::sim {
namespace {

using namespace SimTK;

// Rounding: accelerations up to ~1e4 (light distal links under servo torques of tens of
// N m), from sums of ~100 terms and a 36 x 36 Cholesky solve against Simbody's
// articulated-body recursion: 1e-9 relative to 1 + |ydot|.
constexpr double kRelative = 1e-9;

TEST(ServoDynamics, EqualsSimbodysAccelerations) {
  const Scenario sc = paper_scenario();
  WorldOptions wo;
  wo.sole_floor = sc.simulation.sole_floor;
  wo.box_floor = sc.simulation.box_floor;
  wo.hand_box = sc.simulation.hand_box;
  wo.sole_floor.friction = wo.box_floor.friction = 0.8;
  wo.hand_box.friction = 1.0;
  World w(builtin_robot(), sc, wo);
  State s = w.system.getDefaultState();
  const ServoDynamics sd(w);
  ASSERT_EQ(sd.size(), s.getNY());
  // The joints off a moving reference (mid-quintic from qa to qb), the legs straight.
  std::vector<double> qa(w.joint_link.size()), qb(qa.size()), q(qa.size());
  for (std::size_t j = 0; j < qa.size(); ++j) {
    const bool leg = w.robot.links[static_cast<std::size_t>(w.joint_link[j])].joint.find("LEG") != std::string::npos;
    qa[j] = leg ? 0.0 : 0.05 * std::sin(1.0 + j);
    qb[j] = leg ? 0.0 : qa[j] + 0.0005 * std::cos(2.0 * j);
    q[j] = qa[j] + (leg ? 1e-4 : 0.01) * std::sin(3.0 * j);  // the servos' error: up to 10 mrad
  }
  constexpr double kPeriod_s = 0.005, kAt_s = 0.4 * kPeriod_s;
  w.servo->hold(qa);
  w.servo->command(0.0, qb, kPeriod_s);
  s.setTime(kAt_s);
  const Rotation R_base(BodyRotationSequence, 0.001, XAxis, -0.002, YAxis, 0.03, ZAxis);
  w.set_robot(s, Transform(R_base, Vec3(0, 0, 1.0)), q);
  w.set_box(s, Transform(Vec3(2, 0, 0)));
  w.system.realize(s, Stage::Position);
  double sole_z = Infinity;
  for (const FloorPoint& p : w.contact->floor_points())
    if (p.group != kBoxFloor)
      sole_z = std::min(sole_z, (w.matter.getMobilizedBody(p.body).getBodyTransform(s) * p.station_B)[2] - p.radius);
  w.set_robot(s, Transform(R_base, Vec3(0, 0, 1.0 - sole_z - 0.001)), q);
  w.system.realize(s, Stage::Position);
  const BoxPoint& pad = w.contact->box_points().front();
  const Vec3 c = w.matter.getMobilizedBody(pad.body).getBodyTransform(s) * pad.station_B;
  w.set_box(s, Transform(Vec3(c[0], c[1] - sc.object.size_m.y() / 2 - pad.radius + 0.003, -0.001)));
  // Speeds: the base slowly (its soles stick), the box faster, the joints at up to 0.05 rad/s.
  Vector& u = s.updU();
  for (int i = 0; i < u.size(); ++i) u[i] = 0.05 * std::sin(0.7 * i + 0.3);
  const MobilizedBody& base = w.matter.getMobilizedBody(w.base);
  for (int k = 0; k < 6; ++k) base.setOneU(s, k, 0.002 * std::cos(1.0 + k));
  for (std::size_t j = 0; j < qa.size(); ++j)
    if (w.robot.links[static_cast<std::size_t>(w.joint_link[j])].joint.find("LEG") != std::string::npos)
      w.matter.getMobilizedBody(w.link_body[static_cast<std::size_t>(w.joint_link[j])]).setOneU(s, 0, 0.0);
  w.system.realize(s, Stage::Velocity);
  w.contact->update_anchors(s);
  // Everything a little on from the anchors: the box 1 mm (sliding), the base 0.1 mm.
  Transform Xb = base.getBodyTransform(s);
  Transform Xo = w.matter.getMobilizedBody(w.box).getBodyTransform(s);
  Xb.updP()[0] += 1e-4;
  base.setQToFitTransform(s, Xb);
  Xo.updP() += Vec3(0.001, -0.0005, 0);
  w.set_box(s, Xo);
  w.system.realize(s, Stage::Acceleration);
  int soles = 0, corners = 0, palm = 0, sliding = 0, sticking = 0;
  const auto floor = w.contact->read_floor(s);
  for (std::size_t i = 0; i < floor.size(); ++i)
    if (floor[i].in_contact) (w.contact->floor_points()[i].group == kBoxFloor ? corners : soles)++, (floor[i].sliding ? sliding : sticking)++;
  for (const ContactReading& r : w.contact->read_box(s))
    if (r.in_contact) ++palm, (r.sliding ? sliding : sticking)++;
  std::printf("contacts: %d sole pads, %d box corners, %d palm pads; %d sliding, %d sticking\n", soles, corners, palm, sliding,
              sticking);
  ASSERT_GE(soles, 4);
  ASSERT_GE(corners, 2);
  ASSERT_GE(palm, 2);
  ASSERT_GE(sliding, 1);
  ASSERT_GE(sticking, 1);
  std::vector<double> y(static_cast<std::size_t>(s.getNY())), ydot(y.size());
  for (int i = 0; i < s.getNY(); ++i) y[static_cast<std::size_t>(i)] = s.getY()[i];
  sd.derivative(kAt_s, y.data(), ydot.data());
  const Vector& expected = s.getYDot();
  double worst = 0.0, largest = 0.0;
  for (int i = 0; i < s.getNY(); ++i) {
    const double e = expected[i], got = ydot[static_cast<std::size_t>(i)];
    worst = std::max(worst, std::abs(got - e) / (1 + std::abs(e)));
    largest = std::max(largest, std::abs(e));
    EXPECT_NEAR(got, e, kRelative * (1 + std::abs(e))) << "y[" << i << "] of " << s.getNY();
  }
  std::printf("servo equations against Simbody: largest |ydot| %.3g, worst relative difference %.3g\n", largest, worst);
}

}  // namespace
}  // namespace pivotal::sim
