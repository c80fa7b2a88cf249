// The simulated plant's three units besides the multibody system, each on its own without
// a simulation (sim/src/observation.h): the sensor model (what the controller is given of
// the truth), the trace recorder (what is written, through the trace schema) and the fall
// detector (when the robot has fallen).
#include <gtest/gtest.h>

#include <cmath>

#include "fall_detector.h"
#include "pivotal/models/trace_schema.h"
#include "sensor_model.h"
#include "trace_recorder.h"

namespace pivotal::sim {
namespace {

Observation standing_with_box() {
  Observation o;
  o.t_s = 1.25;
  o.with_box = true;
  o.soles[0].p_W = {0.0, 0.095};
  o.soles[1].p_W = {0.0, -0.095};
  o.soles[0].in_contact = o.soles[1].in_contact = true;
  o.soles[0].f_W_N = {1.0, 2.0, 300.0};
  o.soles[1].f_W_N = {-1.0, 0.5, 290.0};
  o.soles[1].tau_W_Nm = {0.1, -0.2, 0.0};
  o.X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 0.7);
  o.f_H_W_N = {Eigen::Vector3d(0.5, 25.0, 7.0), Eigen::Vector3d(-0.5, -24.0, 7.5)};
  o.p_WH = {Eigen::Vector3d(0.45, -0.175, 0.62), Eigen::Vector3d(0.45, 0.175, 0.62)};
  o.q_rad = {0.1, -0.2};
  o.v_radps = {0.0, 0.3};
  return o;
}

TEST(SensorModel, WithoutNoiseItReadsTheTruthTheAnkleSensorsInControlsOrder) {
  SensorModel m({0.0, 1});
  const Observation o = standing_with_box();
  const control::Sensors& s = m.measure(o);
  EXPECT_EQ(s.t_s, o.t_s);
  EXPECT_EQ(s.f_H_W_N[control::kRight], o.f_H_W_N[0]);
  EXPECT_EQ(s.f_H_W_N[control::kLeft], o.f_H_W_N[1]);
  // The soles are [left, right], the sensors [right, left].
  EXPECT_EQ(s.f_S_W_N[control::kRight], o.soles[1].f_W_N);
  EXPECT_EQ(s.f_S_W_N[control::kLeft], o.soles[0].f_W_N);
  EXPECT_EQ(s.tau_S_W_Nm[control::kRight], o.soles[1].tau_W_Nm);
  EXPECT_EQ(s.q_rad, o.q_rad);
  EXPECT_EQ(s.v_radps, o.v_radps);
  // Without the box, the wrist sensors keep their last reading.
  Observation alone = o;
  alone.with_box = false;
  alone.f_H_W_N[0] = Eigen::Vector3d(9, 9, 9);
  EXPECT_EQ(m.measure(alone).f_H_W_N[control::kRight], o.f_H_W_N[0]);
}

TEST(SensorModel, TheWristNoiseHasItsStandardDeviationAndItsSeedRepeatsIt) {
  constexpr double kSigma_N = 0.5;
  constexpr int kSamples = 20000;
  SensorModel a({kSigma_N, 7}), b({kSigma_N, 7}), c({kSigma_N, 8});
  const Observation o = standing_with_box();
  double sum = 0, sum2 = 0;
  bool same_seed_same = true, other_seed_same = true;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d e = a.measure(o).f_H_W_N[control::kLeft] - o.f_H_W_N[1];
    same_seed_same = same_seed_same && b.measure(o).f_H_W_N[control::kLeft] == a.last().f_H_W_N[control::kLeft];
    other_seed_same = other_seed_same && c.measure(o).f_H_W_N[control::kLeft] == a.last().f_H_W_N[control::kLeft];
    sum += e.sum();
    sum2 += e.squaredNorm();
  }
  const double n = 3.0 * kSamples, mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // 60,000 draws: the mean's sigma is 0.5/245 = 2 mN, the sample sd's 0.3 %; 5 sigma each.
  EXPECT_LT(std::abs(mean), 5 * kSigma_N / std::sqrt(n));
  EXPECT_NEAR(sd, kSigma_N, 5 * kSigma_N / std::sqrt(2 * n));
  EXPECT_TRUE(same_seed_same);
  EXPECT_FALSE(other_seed_same);
  // The truth it reads is left as it was.
  EXPECT_EQ(o.f_H_W_N[1], standing_with_box().f_H_W_N[1]);
}

TEST(TraceRecorder, WritesTheSchemasGroupsTheReadingsAsTheLoggedForcesAndTheTruthBeside) {
  TraceLayout l;
  l.with_box = true;
  l.true_hand_forces = true;
  l.outputs = {{"rh_ref_x", 0.0, "m", "world", ""}, {"phase", 0.0, "1", "-", ""}};
  l.joints = {"J0", "J1"};
  TraceRecorder r(l);
  SensorModel m({0.5, 3});
  const Observation o = standing_with_box();
  const control::Sensors& s = m.measure(o);
  r.record(o, s, {{"rh_ref_x", 0.44, "m", "world", ""}, {"phase", 3.0, "1", "-", ""}});
  const models::Trace& t = r.trace();
  std::vector<std::string> expected;
  namespace ts = models::trace_schema;
  for (const models::ColumnGroup* g : {&ts::kTime, &ts::kRobotCom, &ts::kFeet, &ts::kCop, &ts::kSoleForces, &ts::kWaist,
                                       &ts::kBaseOrientation, &ts::kAngularMomentum, &ts::kObjectPose, &ts::kHandPoints,
                                       &ts::kHandForces, &ts::kFloorForce, &ts::kContactPoint, &ts::kHandCouples,
                                       &ts::kPalmFrames, &ts::kTrueHandForces})
    expected.insert(expected.end(), g->columns.begin(), g->columns.end());
  for (const char* c : {"rh_ref_x", "phase", "q_J0", "q_J1"}) expected.emplace_back(c);
  EXPECT_EQ(t.names, expected);
  ASSERT_EQ(t.rows(), 1u);
  EXPECT_EQ(t.column("rh_fy")[0], s.f_H_W_N[control::kRight].y());
  EXPECT_NE(t.column("rh_fy")[0], o.f_H_W_N[0].y());
  EXPECT_EQ(t.column("rh_true_fy")[0], o.f_H_W_N[0].y());
  EXPECT_EQ(t.column("lf_fz")[0], 300.0);
  EXPECT_EQ(t.column("rf_contact")[0], 1.0);
  EXPECT_EQ(t.column("phase")[0], 3.0);
  EXPECT_EQ(t.column("q_J1")[0], -0.2);
}

TEST(TraceRecorderDeathTest, AnOutputTheLayoutDoesNotHaveIsRefused) {
  TraceLayout l;
  l.outputs = {{"rh_ref_x", 0.0, "m", "world", ""}, {"phase", 0.0, "1", "-", ""}};
  TraceRecorder r(l);
  const Observation o;
  const control::Sensors s;
  EXPECT_DEATH(r.record(o, s, {{"phase", 3.0, "1", "-", ""}, {"rh_ref_x", 0.44, "m", "world", ""}}), "column 0 is 'rh_ref_x', given 'phase'");
}

TEST(FallDetector, ATiltASinkAndTooLongWithoutASoleEachAreAFallAtTheirFirstSample) {
  const auto at = [](double t, double tilt_deg, double z_m, bool support) {
    Observation o;
    o.t_s = t;
    o.base_tilt_deg = tilt_deg;
    o.X_WB.translation() = Eigen::Vector3d(0.0, 0.0, z_m);
    o.soles[0].in_contact = support;
    return o;
  };
  const FallCriteria c;  // 30 deg, 0.15 m, 0.25 s
  {
    FallDetector f(c);
    f.update(at(0.0, 29.9, 0.7, true), 0.7);
    EXPECT_FALSE(f.fell());
    f.update(at(0.005, 30.1, 0.7, true), 0.7);
    f.update(at(0.010, 45.0, 0.1, false), 0.7);  // the first reason stays
    EXPECT_TRUE(f.fell());
    EXPECT_EQ(f.t_s(), 0.005);
    EXPECT_NE(f.reason().find("tilted 30.1"), std::string::npos) << f.reason();
  }
  {
    FallDetector f(c);
    f.update(at(0.0, 0.0, 0.56, true), 0.7);  // 0.14 m below the commanded height: a squat
    EXPECT_FALSE(f.fell());
    f.update(at(0.005, 0.0, 0.54, true), 0.7);
    EXPECT_TRUE(f.fell());
    EXPECT_NE(f.reason().find("sank to 0.54"), std::string::npos) << f.reason();
  }
  {
    FallDetector f(c);
    f.update(at(0.0, 0.0, 0.7, false), 0.7);
    f.update(at(0.2, 0.0, 0.7, true), 0.7);   // support again: the clock restarts
    f.update(at(0.25, 0.0, 0.7, false), 0.7);
    f.update(at(0.5, 0.0, 0.7, false), 0.7);  // 0.25 s (exact in binary): not yet more than the limit
    EXPECT_FALSE(f.fell());
    f.update(at(0.505, 0.0, 0.7, false), 0.7);
    EXPECT_TRUE(f.fell());
    EXPECT_EQ(f.t_s(), 0.505);
    EXPECT_EQ(f.reason(), "no sole touched the floor");
  }
}

}  // namespace
}  // namespace pivotal::sim
