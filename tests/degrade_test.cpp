// The hardware-log degradation (degrade.h) does what it says, checked against facts that do
// not come from it: the columns a simulator alone knows are gone, the rows left are counted
// from the sample rate and the drop fraction, the noise and the bias measured on a constant
// trace match the options within their sampling error, timestamps stay ordered, quaternions
// stay unit, spikes are counted from a threshold no clean reading reaches, and a seed gives
// the same log twice.
#include "degrade.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace pivotal::testing {
namespace {

using models::Trace;

constexpr double kSimPeriod_s = 0.005;  // the simulator's 200 Hz
constexpr std::size_t kSimRows = 20001;  // 100 s at 200 Hz: 10001 rows at 100 Hz

// A sample standard deviation of n Gaussian draws has a relative standard error of
// 1/sqrt(2 (n - 1)); five of them (a chance below 1e-6 that a correct draw falls outside).
double std_tolerance(std::size_t n) { return 5.0 / std::sqrt(2.0 * static_cast<double>(n - 1)); }
// The mean of n draws of standard deviation sigma: five standard errors.
double mean_tolerance(double sigma, std::size_t n) { return 5.0 * sigma / std::sqrt(static_cast<double>(n)); }
// Quaternions are renormalised in double: a few ulps off unit.
constexpr double kUnitQuaternionTolerance = 1e-12;
// t of the sim is i x 0.005 in double; nominal times recovered by rounding are off by ulps.
constexpr double kTimeRoundoff_s = 1e-12;
// No clean reading reaches this: the constant forces are under 4.5 N in magnitude and the
// noise 0.5 N (20 sigma away), while a spike is at least 15 N.
constexpr double kSpikeThreshold_N = 14.9;

// The constants of the test trace.
const Eigen::Vector3d kPosition_m(0.45, 0.0, 0.01);
const Eigen::Quaterniond kOrientation(Eigen::AngleAxisd(5.0 * std::numbers::pi / 180, Eigen::Vector3d(3, -1, 0).normalized()));
const Eigen::Vector3d kForceRight_N(0.5, 4.0, -3.0), kForceLeft_N(-0.5, -4.0, 3.0);
const Eigen::Vector3d kCoupleRight_Nm(0.1, -0.2, 0.3), kCoupleLeft_Nm(-0.1, 0.2, -0.3);

// A simulated trace, constant but for t and com_x, which counts the source row (x 1 mm),
// with every kind of column: SPEC's, the simulator's (fo_*, vtx_*, *_true_*) and extras.
Trace constant_sim_trace(std::size_t rows = kSimRows) {
  Trace tr;
  tr.source = "constant.csv";
  const std::vector<std::string> names = {
      "t",     "obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz", "rh_x",  "rh_y",  "rh_z",
      "lh_x",  "lh_y",  "lh_z",  "rh_fx", "rh_fy",  "rh_fz",  "lh_fx",  "lh_fy",  "lh_fz", "fo_fx", "fo_fy",
      "fo_fz", "vtx_x", "vtx_y", "vtx_z", "rh_tx",  "rh_ty",  "rh_tz",  "lh_tx",  "lh_ty", "lh_tz", "rh_true_fx",
      "rh_true_fy", "rh_true_fz", "lh_true_fx", "lh_true_fy", "lh_true_fz", "com_x", "com_y", "com_z",
      "q_CHEST_JOINT0"};
  for (const auto& n : names) tr.add_column(n);
  const Eigen::Quaterniond& q = kOrientation;
  for (std::size_t i = 0; i < rows; ++i) {
    const double t = static_cast<double>(i) * kSimPeriod_s;
    const Eigen::Vector3d& fR = kForceRight_N;
    const Eigen::Vector3d& fL = kForceLeft_N;
    const std::vector<double> row = {
        t, kPosition_m.x(), kPosition_m.y(), kPosition_m.z(), q.w(), q.x(), q.y(), q.z(), 0.45, -0.175, 0.62,
        0.45, 0.175, 0.62, fR.x(), fR.y(), fR.z(), fL.x(), fL.y(), fL.z(), 0.0, 0.0, 29.4,
        0.35, -0.175, 0.0, kCoupleRight_Nm.x(), kCoupleRight_Nm.y(), kCoupleRight_Nm.z(), kCoupleLeft_Nm.x(),
        kCoupleLeft_Nm.y(), kCoupleLeft_Nm.z(), fR.x(), fR.y(), fR.z(), fL.x(), fL.y(), fL.z(),
        0.001 * static_cast<double>(i), 0.0, 0.7, 0.25};
    tr.append_row(row);
  }
  return tr;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::vector<double> minus(const std::vector<double>& v, double c) {
  std::vector<double> r(v);
  for (double& x : r) x -= c;
  return r;
}

DegradeOptions no_jitter() {
  DegradeOptions o;
  o.time_jitter_s = 0.0;
  return o;
}

TEST(Degrade, RemovesTheSimulatorsColumnsOnly) {
  const Trace sim = constant_sim_trace(1001);
  const Trace log = degrade_to_hardware_log(sim);
  std::vector<std::string> expected;
  for (const auto& n : sim.names)
    if (n.rfind("fo_", 0) != 0 && n.rfind("vtx_", 0) != 0 && n.find("_true_") == std::string::npos) expected.push_back(n);
  EXPECT_EQ(log.names, expected);
  for (const char* gone : {"fo_fz", "vtx_x", "rh_true_fx", "lh_true_fz"}) EXPECT_FALSE(log.has(gone)) << gone;
  for (const char* kept : {"t", "obj_qw", "rh_fz", "rh_tx", "com_x", "q_CHEST_JOINT0"}) EXPECT_TRUE(log.has(kept)) << kept;

  DegradeOptions keep;
  keep.drop_simulator_columns = false;
  EXPECT_EQ(degrade_to_hardware_log(sim, keep).names, sim.names);
}

TEST(Degrade, DecimatesTo100HzThenDropsOnePercent) {
  const Trace log = degrade_to_hardware_log(constant_sim_trace(), no_jitter());
  // 20001 rows at 200 Hz keep rows 0, 2, ..., 20000 at 100 Hz: 10001; 1 % of those, 100, lost.
  const std::size_t decimated = (kSimRows + 1) / 2;
  const std::size_t lost = static_cast<std::size_t>(std::llround(0.01 * static_cast<double>(decimated)));
  ASSERT_EQ(log.rows(), decimated - lost);
  ASSERT_EQ(log.rows(), 9901u);
  // Each row is an even source row, in order, t and the row counter still together.
  const auto& t = log.column("t");
  const auto& counter = log.column("com_x");
  long previous = -1;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    const long source = std::lround(counter[i] / 0.001);
    ASSERT_EQ(source % 2, 0) << "row " << i;
    ASSERT_GT(source, previous) << "row " << i;
    ASSERT_EQ(t[i], static_cast<double>(source) * kSimPeriod_s) << "row " << i;
    previous = source;
  }
}

TEST(Degrade, JitteredTimeStaysStrictlyIncreasingWithinTwoMilliseconds) {
  const Trace log = degrade_to_hardware_log(constant_sim_trace());
  const auto& t = log.column("t");
  std::vector<double> jitter;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (i > 0) {
      ASSERT_GT(t[i], t[i - 1]) << "row " << i;
    }
    const double nominal = std::round(t[i] / 0.01) * 0.01;  // 100 Hz; the jitter is below half of 10 ms
    jitter.push_back(t[i] - nominal);
    ASSERT_LE(std::abs(jitter.back()), 0.002 + kTimeRoundoff_s) << "row " << i;
  }
  // Uniform on [-a, a]: mean 0, variance a^2 / 3; the sample variance's relative standard
  // error is sqrt(4/45) x 3 / sqrt(n) (fourth moment a^4 / 5).
  const double a = 0.002, n = static_cast<double>(jitter.size());
  EXPECT_NEAR(mean(jitter), 0.0, 5 * a / std::sqrt(3 * n));
  const double var = stddev(jitter) * stddev(jitter);
  EXPECT_NEAR(var / (a * a / 3), 1.0, 5 * std::sqrt(4.0 / 45.0) * 3 / std::sqrt(n));

  // At the full 200 Hz (5 ms apart) the 2 ms jitter still cannot reorder rows; 3 ms could.
  DegradeOptions full;
  full.rate_hz = 0.0;
  const Trace at200 = degrade_to_hardware_log(constant_sim_trace(), full);
  const auto& t2 = at200.column("t");
  for (std::size_t i = 1; i < at200.rows(); ++i) ASSERT_GT(t2[i], t2[i - 1]) << "row " << i;
  full.time_jitter_s = 0.003;
  try {
    degrade_to_hardware_log(constant_sim_trace(), full);
    FAIL() << "a 3 ms jitter on 5 ms rows was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time_jitter_s: expected below half the kept rows' least spacing"), std::string::npos)
        << e.what();
  }
}

TEST(Degrade, NoiseHasTheStatedStandardDeviation) {
  const DegradeOptions o;
  const Trace sim = constant_sim_trace();
  const Trace log = degrade_to_hardware_log(sim, o);
  const std::size_t n = log.rows();
  const double tol = std_tolerance(n);
  const auto expect_std = [&](const char* name, double sigma) {
    EXPECT_NEAR(stddev(log.column(name)) / sigma, 1.0, tol) << name;
  };
  for (const char* c : {"obj_x", "obj_y", "obj_z"}) expect_std(c, 0.001);
  for (const char* c : {"rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz"}) expect_std(c, 0.5);
  for (const char* c : {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"}) expect_std(c, 0.05);

  // Orientation: the rotation q_log q_true^-1, as a rotation vector, is Gaussian per axis.
  std::vector<double> r[3];
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond q(log.column("obj_qw")[i], log.column("obj_qx")[i], log.column("obj_qy")[i],
                               log.column("obj_qz")[i]);
    const Eigen::AngleAxisd d(q * kOrientation.conjugate());
    const Eigen::Vector3d v = d.angle() * d.axis();
    for (int k = 0; k < 3; ++k) r[k].push_back(v[k]);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(stddev(r[k]) / (0.5 * std::numbers::pi / 180), 1.0, tol) << "axis " << k;
    EXPECT_NEAR(mean(r[k]), 0.0, mean_tolerance(0.5 * std::numbers::pi / 180, n)) << "axis " << k;
  }

  // What a real robot logs without this noise model is passed through exactly.
  for (const char* c : {"rh_x", "lh_z", "com_y", "com_z", "q_CHEST_JOINT0"})
    for (double v : log.column(c)) ASSERT_EQ(v, sim.column(c)[0]) << c;
}

TEST(Degrade, BiasIsOnTheRightWristsFzByDefault) {
  const Trace log = degrade_to_hardware_log(constant_sim_trace());
  const std::size_t n = log.rows();
  const double tol = mean_tolerance(0.5, n);  // 0.025 N on 9901 rows
  EXPECT_NEAR(mean(minus(log.column("rh_fz"), kForceRight_N.z())), 1.5, tol);
  EXPECT_NEAR(mean(minus(log.column("rh_fx"), kForceRight_N.x())), 0.0, tol);
  EXPECT_NEAR(mean(minus(log.column("rh_fy"), kForceRight_N.y())), 0.0, tol);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(mean(minus(log.column(models::kHandForceColumns[static_cast<std::size_t>(3 + k)]), kForceLeft_N[k])), 0.0, tol);

  DegradeOptions left;
  left.bias_right_N.setZero();
  left.bias_left_N = Eigen::Vector3d(0, 0, -2.0);
  const Trace l = degrade_to_hardware_log(constant_sim_trace(), left);
  EXPECT_NEAR(mean(minus(l.column("rh_fz"), kForceRight_N.z())), 0.0, tol);
  EXPECT_NEAR(mean(minus(l.column("lh_fz"), kForceLeft_N.z())), -2.0, tol);
}

TEST(Degrade, QuaternionsStayUnitEvenUnderLargeNoise) {
  DegradeOptions o;
  for (double deg : {0.5, 30.0}) {
    o.orientation_noise_deg = deg;
    const Trace log = degrade_to_hardware_log(constant_sim_trace(2001), o);
    for (std::size_t i = 0; i < log.rows(); ++i) {
      const Eigen::Vector4d q(log.column("obj_qw")[i], log.column("obj_qx")[i], log.column("obj_qy")[i],
                              log.column("obj_qz")[i]);
      ASSERT_NEAR(q.norm(), 1.0, kUnitQuaternionTolerance) << deg << " deg, row " << i;
    }
  }
}

TEST(Degrade, SpikesAreCountedLogUniformAndLeaveTheRestAlone) {
  DegradeOptions o;
  o.spikes.enabled = true;
  o.spikes.extreme = true;
  const Trace log = degrade_to_hardware_log(constant_sim_trace(), o);
  const Trace clean = degrade_to_hardware_log(constant_sim_trace(), DegradeOptions{});
  const std::size_t n = log.rows();
  const std::size_t expected = static_cast<std::size_t>(std::llround(0.02 * static_cast<double>(n)));  // 198
  std::size_t spikes = 0, extreme = 0, negative = 0;
  std::set<std::size_t> rows_hit, channels_hit;
  std::vector<double> log_magnitude;
  for (std::size_t j = 0; j < models::kHandForceColumns.size(); ++j) {
    const auto& c = log.column(models::kHandForceColumns[j]);
    const auto& c0 = clean.column(models::kHandForceColumns[j]);
    for (std::size_t i = 0; i < n; ++i) {
      const double m = std::abs(c[i]);
      if (m < kSpikeThreshold_N) {
        ASSERT_EQ(c[i], c0[i]) << "an unspiked reading changed with spikes on, row " << i;
        continue;
      }
      EXPECT_TRUE(rows_hit.insert(i).second) << "two spikes in row " << i;
      channels_hit.insert(j);
      if (c[i] < 0) ++negative;
      if (m == 1e150) {
        ++extreme;
        continue;
      }
      ++spikes;
      EXPECT_GE(m, 15.0);
      EXPECT_LE(m, 1e6);
      log_magnitude.push_back(std::log(m));
    }
  }
  EXPECT_EQ(spikes, expected);
  EXPECT_EQ(extreme, 1u);
  EXPECT_EQ(channels_hit.size(), 6u);  // each missed with chance (5/6)^199
  // Signs 50/50 and log-magnitudes uniform: five standard errors of a binomial share and
  // of a uniform's mean (width w: sd w / sqrt(12)).
  const double total = static_cast<double>(spikes + extreme);
  EXPECT_NEAR(static_cast<double>(negative) / total, 0.5, 5 * 0.5 / std::sqrt(total));
  const double lo = std::log(15.0), hi = std::log(1e6);
  EXPECT_NEAR(mean(log_magnitude), 0.5 * (lo + hi), 5 * (hi - lo) / std::sqrt(12.0 * static_cast<double>(spikes)));

  // Spikes replace readings; the pose and the times are untouched by them.
  EXPECT_EQ(log.column("t"), clean.column("t"));
  EXPECT_EQ(log.column("obj_qx"), clean.column("obj_qx"));
}

TEST(Degrade, SameSeedSameLogOtherSeedOtherLog) {
  DegradeOptions o;
  o.spikes.enabled = true;
  o.seed = 42;
  const Trace sim = constant_sim_trace(4001);
  const Trace a = degrade_to_hardware_log(sim, o), b = degrade_to_hardware_log(sim, o);
  ASSERT_EQ(a.names, b.names);
  EXPECT_EQ(a.columns, b.columns);  // bit for bit
  o.seed = 43;
  const Trace c = degrade_to_hardware_log(sim, o);
  EXPECT_NE(a.column("t"), c.column("t"));
  EXPECT_NE(a.column("rh_fz"), c.column("rh_fz"));
}

TEST(Degrade, BadOptionsAndTracesSayWhatIsWrong) {
  const Trace sim = constant_sim_trace(101);
  const auto message = [&](const DegradeOptions& o, const Trace& tr) {
    try {
      degrade_to_hardware_log(tr, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  DegradeOptions o;
  o.drop_fraction = 1.5;
  EXPECT_EQ(message(o, sim), "degrade: drop_fraction: expected in [0, 1), got 1.500000");
  o = {};
  o.rate_hz = 70.0;  // 200 Hz / 70 Hz = 2.86
  EXPECT_NE(message(o, sim).find("rate_hz: expected the source's 200.000000 Hz divided by a whole number, got 70.000000 Hz"),
            std::string::npos)
      << message(o, sim);
  o = {};
  o.spikes.enabled = true;
  o.spikes.min_N = 0.0;
  EXPECT_EQ(message(o, sim), "degrade: spikes.min_N: expected > 0, got 0.000000");
  Trace no_forces;
  no_forces.add_column("t");
  for (int i = 0; i < 10; ++i) no_forces.append_row(std::vector<double>{i * kSimPeriod_s});
  no_forces.source = "bare.csv";
  o = {};
  o.spikes.enabled = true;
  EXPECT_EQ(message(o, no_forces), "degrade: spikes: expected rh_f* or lh_f* columns in bare.csv");
  Trace backwards = no_forces;
  backwards.columns[0][5] = backwards.columns[0][4];
  EXPECT_NE(message({}, backwards).find("expected t strictly increasing, row 5"), std::string::npos) << message({}, backwards);
}

}  // namespace
}  // namespace pivotal::testing
