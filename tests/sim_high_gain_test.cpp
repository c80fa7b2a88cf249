// The high-gain plant (models::PlantKind::HighGain: every joint follows its reference as
// prescribed motion) against what it did not compute:
// - Newton-Euler for the free base: the robot in the air swinging its arms on a prescribed
//   motion. No external force but gravity acts, so its CoM falls on the parabola
//   c0 - g t^2 / 2 and its angular momentum about the CoM stays zero, however the base
//   moves in reaction (and it must move: else the check says nothing);
// - the joint torques the prescribed motion takes, in a pose held still: gravity's
//   generalized forces J^T m g, computed by Simbody from the bodies' weights;
// - the torque-servo plant on a quasi-static case: standing 4 s with the box beside.
// (The reduced equations dopri5 integrates against Simbody's: tests/sim_equations_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>

#include "pivotal/sim/simulation.h"
#include "stepper.h"
#include "world.h"

namespace pivotal::sim {
namespace {

using namespace SimTK;

constexpr double kG = 9.80665;

// The integration runs at accuracy 1e-7 for 1 s: its position error is ~1e-8 m (measured
// 2026-12-19: the CoM 1.1e-8 m off the parabola); rounding far below. 1e-6 m leaves two
// decades.
constexpr double kAccuracy = 1e-7;
constexpr double kComTolerance_m = 1e-6;
// Momenta of a 58 kg robot moving its arms at ~1 rad/s: ~1 kg m^2/s (angular, about the
// CoM), ~10 kg m/s (linear, after a second's fall); integration error relative 1e-7 of
// that, ~1e-6 (measured 2026-12-19, RK-Merson: |L| 2.1e-7, |P - M v| 1.3e-6). 1e-5 leaves
// a decade over the larger.
// Measured besides, not tested: Simbody's SemiExplicitEuler2 at the same 1e-7 keeps them
// only to 1.5e-3 and 1.4e-2 (the CoM 75 um off the parabola; at 1e-4, 2.8 mm and 0.45 kg m/s),
// why it is not the high-gain plant's default integrator.
constexpr double kMomentumTolerance = 1e-5;
// The base must move by much more than the CoM tolerance, or the test could not fail
// (measured: 13 mm).
constexpr double kBaseMustMove_m = 1e-3;

// The high-gain robot without the box, 6 m above the floor (it falls 4.9 m in a second,
// touching nothing), at rest in pose q (all zero if empty).
struct FloatingRobot {
  const RobotModel& robot = builtin_robot();
  Scenario sc = paper_scenario();
  World w;
  State s;
  std::vector<double> q;
  explicit FloatingRobot(std::vector<double> pose = {})
      : w(robot, sc, options()), s(w.system.getDefaultState()), q(std::move(pose)) {
    if (q.empty()) q.assign(w.joint_link.size(), 0.0);
    w.set_robot(s, Transform(Vec3(0, 0, 6.0)), q);
    w.servo->hold(q);
  }
  static WorldOptions options() {
    WorldOptions wo;
    wo.with_box = false;
    wo.prescribed_joints = true;
    return wo;
  }
};

// Three integrators on the same prescribed motion: dopri5 on the reduced equations, the
// plant's default, and Simbody's RK-Merson, at the tolerances above (measured 2026-12-20,
// dopri5: the CoM 3.4e-8 m off, |L| 9.3e-7, |P - M v| 3.0e-6, in 1/30 of RK-Merson's
// time); and Simbody's BDF CPodes, a second algorithm, which needs a tighter accuracy for
// the same error (measured 2026-12-19: at 1e-7 the CoM 5e-6 m off and the momenta to
// 6.5e-4; at 1e-9, 1.5e-7 m and 2.0e-5): at 1e-9, with 1e-6 m and 1e-4.
struct FloatingCase {
  const char* name;
  IntegratorKind kind;
  double accuracy, com_m, momentum;
};
void PrintTo(const FloatingCase& c, std::ostream* os) { *os << c.name; }
class HighGainFloating : public ::testing::TestWithParam<FloatingCase> {};

TEST_P(HighGainFloating, ARobotSwingingItsArmsKeepsItsCoMOnTheParabola) {
  FloatingRobot f;
  const RobotModel& robot = f.robot;
  World& w = f.w;
  State& s = f.s;
  const std::vector<double> q = f.q;
  w.system.realize(s, Stage::Acceleration);
  const Vec3 c0 = w.robot_com(s);
  const Vec3 base0 = w.matter.getMobilizedBody(w.base).getBodyTransform(s).p();

  // Both arms swing forward and back (shoulder pitch, elbow) and the right one sideways,
  // asymmetric, so the base must both translate and turn to keep the momentum.
  std::vector<std::size_t> swing;
  std::vector<double> amplitude;
  for (std::size_t j = 0; j < w.joint_link.size(); ++j) {
    const std::string& name = robot.links[static_cast<std::size_t>(w.joint_link[j])].joint;
    if (name == "RARM_JOINT0") swing.push_back(j), amplitude.push_back(0.8);
    if (name == "RARM_JOINT1") swing.push_back(j), amplitude.push_back(-0.5);
    if (name == "RARM_JOINT3") swing.push_back(j), amplitude.push_back(-0.9);
    if (name == "LARM_JOINT0") swing.push_back(j), amplitude.push_back(-0.4);
  }
  ASSERT_EQ(swing.size(), 4u);
  StepperOptions so;
  so.kind = GetParam().kind;
  so.accuracy = GetParam().accuracy;
  so.period_s = 0.005;
  so.end_s = 1.0;
  so.prescribed_motion = true;
  double worst_com = 0.0, worst_L = 0.0, worst_P = 0.0, base_motion = 0.0;
  run(
      w.system, s, so,
      [&](State& st) {
        std::vector<double> cmd = q;
        const double t_next = st.getTime() + so.period_s;
        for (std::size_t k = 0; k < swing.size(); ++k) cmd[swing[k]] = amplitude[k] * std::sin(2 * M_PI * t_next);
        w.servo->command(st.getTime(), cmd, so.period_s);
        return false;
      },
      [&](const State& st) {
        w.system.realize(st, Stage::Velocity);
        const double t = st.getTime();
        const Vec3 c = w.robot_com(st);
        const Vec3 expected = c0 - Vec3(0, 0, 0.5 * kG * t * t);
        worst_com = std::max(worst_com, (c - expected).norm());
        const SpatialVec L = w.matter.calcSystemCentralMomentum(st);
        worst_L = std::max(worst_L, L[0].norm());
        // The linear momentum: M times the CoM's velocity on the parabola, -g t.
        worst_P = std::max(worst_P, (L[1] - w.robot_mass_kg(st) * Vec3(0, 0, -kG * t)).norm());
        // The base, with the fall taken out: it moves to keep the momentum.
        const Vec3 pb = w.matter.getMobilizedBody(w.base).getBodyTransform(st).p();
        base_motion = std::max(base_motion, (pb - base0 + Vec3(0, 0, 0.5 * kG * t * t)).norm());
      },
      &w);
  std::printf("floating: base moved %.3g m, CoM off the parabola %.3g m, |L| %.3g, |P - M v| %.3g\n", base_motion, worst_com,
              worst_L, worst_P);
  EXPECT_GT(base_motion, kBaseMustMove_m);
  EXPECT_LT(worst_com, GetParam().com_m);
  EXPECT_LT(worst_L, GetParam().momentum);
  EXPECT_LT(worst_P, GetParam().momentum);
  // The joints followed the motion they were given (one period late, the quintic's latency).
  const std::vector<double> q1 = w.joint_angles(s);
  for (std::size_t k = 0; k < swing.size(); ++k) EXPECT_NEAR(q1[swing[k]], 0.0, 1e-9) << "swing joint " << k;
}

constexpr double kCpodesAccuracy = 1e-9;
constexpr double kCpodesMomentumTolerance = 1e-4;
INSTANTIATE_TEST_SUITE_P(
    Integrators, HighGainFloating,
    ::testing::Values(
        FloatingCase{"dopri5", IntegratorKind::DormandPrince, kAccuracy, kComTolerance_m, kMomentumTolerance},
        FloatingCase{"rk_merson", IntegratorKind::RungeKuttaMerson, kAccuracy, kComTolerance_m, kMomentumTolerance},
        FloatingCase{"cpodes", IntegratorKind::CPodes, kCpodesAccuracy, kComTolerance_m, kCpodesMomentumTolerance}),
    [](const ::testing::TestParamInfo<FloatingCase>& i) { return std::string(i.param.name); });

// The implied torques are Simbody's motion multipliers. Two closed forms at rest (zero
// velocities): in free fall every body accelerates at g together and a pose takes no
// joint torque; with the base held, the joints take the torques that cancel gravity's
// generalized forces J^T m g (computed here from the bodies' weights, not by the plant).
constexpr double kFreeFallTorque_Nm = 1e-9;  // rounding of sums of ~100 N m terms
constexpr double kHeldTorque_Nm = 1e-9;      // the same, relative to the torque (+1 N m)

TEST(HighGainPlant, ImpliedTorquesVanishInFreeFallAndCancelGravityWithTheBaseHeld) {
  std::vector<double> pose(30);
  for (std::size_t j = 0; j < pose.size(); ++j) pose[j] = 0.1 * std::sin(static_cast<double>(j));  // off symmetry
  FloatingRobot f(pose);
  World& w = f.w;
  State& s = f.s;
  w.system.realize(s, Stage::Time);
  w.system.prescribeQ(s);
  w.system.realize(s, Stage::Acceleration);
  Vector tau;
  w.matter.findMotionForces(s, tau);
  ASSERT_EQ(tau.size(), s.getNU());
  double largest = 0.0;
  for (int i = 0; i < tau.size(); ++i) largest = std::max(largest, std::abs(tau[i]));
  EXPECT_LT(largest, kFreeFallTorque_Nm);
  // Not vacuous: the same pose with the base held (locked: its acceleration zero) takes
  // the weight's torques, of order 10 N m.
  State s2 = s;
  w.matter.getMobilizedBody(w.base).lock(s2, Motion::Acceleration);
  w.system.realize(s2, Stage::Acceleration);
  const std::vector<double> tau2 = w.prescribed_joint_torques(s2);
  Vector_<SpatialVec> weight(w.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  for (MobilizedBodyIndex b(1); b < w.matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = w.matter.getMobilizedBody(b);
    const Vec3 f(0, 0, -mb.getBodyMass(s2) * kG);
    weight[b] = SpatialVec(mb.getBodyRotation(s2) * mb.getBodyMassCenterStation(s2) % f, f);
  }
  Vector gravity;
  w.matter.multiplyBySystemJacobianTranspose(s2, weight, gravity);
  double largest_joint = 0.0;
  for (std::size_t k = 0; k < w.servo->joints().size(); ++k) {
    const int u = w.matter.getMobilizedBody(w.servo->joints()[k].body).getFirstUIndex(s2);
    // The joint applies the torque that cancels gravity's: tau + J^T m g = 0.
    EXPECT_NEAR(tau2[k], -gravity[u], kHeldTorque_Nm * (1 + std::abs(gravity[u]))) << "joint " << k;
    largest_joint = std::max(largest_joint, std::abs(gravity[u]));
  }
  EXPECT_GT(largest_joint, 1.0);
}

// dopri5 on the reduced equations against Simbody's RK-Merson on its own realisation, a
// second algorithm on a second evaluation of the same model, over the whole paper task
// (contacts made and broken, stick-slip, the palms letting go): dopri5 at the task's
// accuracy 1e-4 against RK-Merson at 1e-5, sample by sample. Measured 2026-12-20: the
// object within 2.8e-6 m, the robot's CoM 3.4e-6 m, a wrist force 0.048 N (`pivotal
// validate`: p_s 6e-5 m, a grip 0.015 N). That is mostly RK-Merson's own error: against
// dopri5 at 1e-6, RK-Merson at 1e-5 is off by 2.8e-6 m, 3.4e-6 m, 0.028 N and dopri5 at
// 1e-4 by 3.6e-7 m, 4.5e-7 m, 0.014 N. Bounds: three times the sum of the two runs' own
// errors. RK-Merson at 1e-4 is no reference: while the palms let go its balancing point
// errs by 26 mm.
constexpr double kTaskPose_m = 1e-5, kTaskCom_m = 1.5e-5, kTaskForce_N = 0.15;

TEST(HighGainPlant, Dopri5AgreesWithRkMersonOnThePaperTask) {
  Scenario hg = paper_scenario();
  hg.simulation.plant = PlantKind::HighGain;
  hg.simulation.integrator = IntegratorKind::DormandPrince;
  Scenario ref = hg;
  ref.simulation.integrator = IntegratorKind::RungeKuttaMerson;
  SimulationOptions o;
  o.task = SimulationTask::Pivot;
  const SimulationResult a = simulate(hg, o);
  o.accuracy = 1e-5;
  const SimulationResult b = simulate(ref, o);
  ASSERT_FALSE(a.failed) << a.failure;
  ASSERT_FALSE(b.failed) << b.failure;
  EXPECT_EQ(a.integrator, "dopri5");
  EXPECT_EQ(b.integrator, "rk-merson");
  ASSERT_EQ(a.trace.rows(), b.trace.rows());
  const auto largest = [&](std::initializer_list<const char*> cols) {
    double worst = 0.0;
    for (const char* c : cols) {
      const auto& x = a.trace.column(c);
      const auto& y = b.trace.column(c);
      for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(x[i] - y[i]));
    }
    return worst;
  };
  const double pose = largest({"obj_x", "obj_y", "obj_z"}), com = largest({"com_x", "com_y", "com_z"}),
               force = largest({"rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz"});
  std::printf("paper task, dopri5 at 1e-4 against rk-merson at 1e-5: object %.3g m, CoM %.3g m, wrist force %.3g N\n", pose,
              com, force);
  EXPECT_LT(pose, kTaskPose_m);
  EXPECT_LT(com, kTaskCom_m);
  EXPECT_LT(force, kTaskForce_N);
}

// Standing with the box for 4 s, the two plants must agree where the servos' compliance
// does not matter. The torque-servo joints sag under the robot's weight by ~1 mrad (the
// robot profile's argument), which moves the CoM ~1 mm at the 1 m lever; the CoP follows
// the CoM in statics (measured 2026-12-19: CoM x 0.5 mm apart, CoP x 0.8 mm). Foot
// loads: robot and scene are symmetric about the sagittal plane, so each sole carries half
// the weight in both plants whatever the sagittal sag and sway (measured: equal to
// 1e-3 N); 0.5 N (0.1 % of the weight) fails any lateral difference between the plants.
constexpr double kStandFor_s = 4.0;
constexpr double kStandFrom_s = 2.0;
constexpr double kStandCom_m = 2e-3;
constexpr double kStandCop_m = 4e-3;
constexpr double kStandFootLoad_N = 0.5;
// The box stands untouched beside the robot in both, on the same floor contact: only the
// integrators' errors tell its poses apart: at most the positions' absolute tolerance at
// accuracy 1e-4, 1e-6 m (measured: 8e-9 m).
constexpr double kStandBox_m = 1e-6;

TEST(HighGainPlant, AgreesWithTheTorqueServoPlantStandingWithTheBox) {
  Scenario hg = paper_scenario();
  hg.simulation.plant = PlantKind::HighGain;
  hg.simulation.integrator = IntegratorKind::DormandPrince;
  SimulationOptions o;
  o.task = SimulationTask::StandWithBox;
  o.duration_s = kStandFor_s;
  const SimulationResult servo = simulate(paper_scenario(), o);
  const SimulationResult high = simulate(hg, o);
  ASSERT_FALSE(servo.failed) << servo.failure;
  ASSERT_FALSE(high.failed) << high.failure;
  EXPECT_EQ(servo.plant, "torque-servo");
  EXPECT_EQ(high.plant, "high-gain");
  ASSERT_FALSE(servo.fell);
  ASSERT_FALSE(high.fell);
  const auto last = [](const SimulationResult& r, const char* c) { return r.trace.column(c).back(); };
  // The robot sways on its compliant soles (~1.2 Hz, the CoP +-9 mm about the CoM's
  // projection, in both plants): compared are the means over the last two seconds,
  // about 2.5 sway periods (what is left of a period's phase: ~1/5 of the sway amplitude
  // over the window, ~2 mm of the CoP's).
  const auto mean = [](const SimulationResult& r, const char* c) {
    const auto& t = r.trace.column("t");
    const auto& v = r.trace.column(c);
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= kStandFrom_s) sum += v[i], ++n;
    return sum / n;
  };
  for (const char* c : {"com_x", "com_y", "com_z", "zmp_x", "zmp_y", "lf_fz", "rf_fz"})
    std::printf("standing, mean over the last 2 s: %s high-gain %.6g, torque-servo %.6g\n", c, mean(high, c), mean(servo, c));
  for (const char* c : {"obj_x", "obj_y", "obj_z"})
    std::printf("standing, final: %s high-gain %.9g, torque-servo %.9g\n", c, last(high, c), last(servo, c));
  for (const char* c : {"com_x", "com_y", "com_z"}) EXPECT_NEAR(mean(high, c), mean(servo, c), kStandCom_m) << c;
  for (const char* c : {"zmp_x", "zmp_y"}) EXPECT_NEAR(mean(high, c), mean(servo, c), kStandCop_m) << c;
  for (const char* c : {"lf_fz", "rf_fz"}) EXPECT_NEAR(mean(high, c), mean(servo, c), kStandFootLoad_N) << c;
  for (const char* c : {"obj_x", "obj_y", "obj_z"}) EXPECT_NEAR(last(high, c), last(servo, c), kStandBox_m) << c;
  // The torques the high-gain joints took: reported for every joint, within the URDF's
  // limits standing, the legs' of the size of holding the robot.
  ASSERT_EQ(high.implied_torques.size(), 30u);
  EXPECT_TRUE(servo.implied_torques.empty());
  double legs = 0.0;
  for (const ImpliedTorque& t : high.implied_torques) {
    if (t.joint.rfind("RLEG", 0) == 0 || t.joint.rfind("LLEG", 0) == 0) legs = std::max(legs, t.max_abs_Nm);
    if (t.effort_Nm > 0) {
      EXPECT_LT(t.max_abs_Nm, t.effort_Nm) << t.joint;
    }
  }
  EXPECT_GT(legs, 10.0);  // the knees hold ~ M g / 2 x 0.05 m at half-sitting; the ankles more
  ASSERT_TRUE(high.trace.has("torque_effort_ratio"));
}

}  // namespace
}  // namespace pivotal::sim
