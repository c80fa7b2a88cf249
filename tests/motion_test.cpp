// The smoothing differentiator of the object's pose (analysis/motion.h) against closed
// forms: a rotation about a fixed axis with constant angular acceleration and an origin
// with constant acceleration are polynomials of degree 2 in time, which the local fits
// reproduce exactly, on jittered timestamps too; and the even/odd half fits that the
// identification uses as instruments carry independent noise.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "pivotal/analysis/motion.h"
#include "pivotal/models/error.h"
#include "pivotal/models/trace.h"

namespace pivotal::analysis {
namespace {

const Eigen::Vector3d kAxis = Eigen::Vector3d(1.0, -0.5, 0.3).normalized();
constexpr double kOmega0 = 0.2, kAlpha = 0.6;  // rad/s, rad/s^2
const Eigen::Vector3d kP0(0.5, 0.1, 0.0), kV0(0.02, -0.01, 0.0), kA(0.1, 0.05, -0.02);  // m, m/s, m/s^2
const Eigen::Matrix3d kR0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();

Eigen::Matrix3d R_at(double t) {
  return Eigen::AngleAxisd(kOmega0 * t + 0.5 * kAlpha * t * t, kAxis).toRotationMatrix() * kR0;
}
Eigen::Vector3d p_at(double t) { return kP0 + kV0 * t + 0.5 * kA * t * t; }

// A 100 Hz log over 2 s, timestamps jittered by up to +-jitter, orientation noise (deg).
models::Trace pose_log(double jitter_s, double noise_deg, std::uint64_t seed) {
  models::Trace tr;
  for (const char* c : {"t", "obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz"}) tr.add_column(c);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jit(-jitter_s, jitter_s);
  std::normal_distribution<double> nz(0.0, noise_deg * M_PI / 180.0);
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i + (i > 0 && i < 200 ? jit(rng) : 0.0);
    Eigen::Matrix3d R = R_at(t);
    if (noise_deg > 0) {
      const Eigen::Vector3d r(nz(rng), nz(rng), nz(rng));
      R = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix() * R;
    }
    const Eigen::Quaterniond q(R);
    const Eigen::Vector3d p = p_at(t);
    const double row[8] = {t, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
    tr.append_row(row, 8);
  }
  return tr;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Rounding only: the fits are exact for these polynomials (1e-9 of their scales).
constexpr double kExactRotation_rad = 1e-9, kExactRate_radps = 1e-7, kExactAcceleration = 1e-6;

void expect_exact(const models::Trace& log, const ObjectMotion& m) {
  const auto& t = log.column("t");
  int valid = 0;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (!m.valid[i]) continue;
    ++valid;
    const double ti = t[i];
    EXPECT_LT(angle_between(m.R_WO[i], R_at(ti)), kExactRotation_rad) << ti;
    EXPECT_LT((m.p_WO[i] - p_at(ti)).norm(), kExactRotation_rad) << ti;
    EXPECT_LT((m.w_W[i] - (kOmega0 + kAlpha * ti) * kAxis).norm(), kExactRate_radps) << ti;
    EXPECT_LT((m.alpha_W[i] - kAlpha * kAxis).norm(), kExactAcceleration) << ti;
    EXPECT_LT((m.a_WO[i] - kA).norm(), kExactAcceleration) << ti;
  }
  // Valid wherever the +-0.4 s rate window fits: t in [0.4, 1.6] s, ~121 of 201 rows.
  EXPECT_GE(valid, 110);
}

TEST(Motion, ConstantAccelerationIsExactOnJitteredTimestamps) {
  const auto log = pose_log(0.002, 0.0, 1);
  expect_exact(log, object_motion(log));
}

TEST(Motion, EachParityHalfIsExactToo) {
  const auto log = pose_log(0.002, 0.0, 2);
  for (int parity = 0; parity < 2; ++parity) expect_exact(log, object_motion_half(log, parity));
}

TEST(Motion, HalfFitsCarryIndependentNoiseAndTheScatterIsTheNoise) {
  // 0.5 deg per axis: the errors of the even and the odd fits at the same rows are
  // uncorrelated (what makes one the other's instrument); each correlates with the full
  // fit, which shares its rows.
  constexpr double kNoise_deg = 0.5;
  const auto log = pose_log(0.0, kNoise_deg, 3);
  const ObjectMotion full = object_motion(log), a = object_motion_half(log, 0), b = object_motion_half(log, 1);
  const auto& t = log.column("t");
  double saa = 0, sbb = 0, sab = 0, sff = 0, sfa = 0;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (!(full.valid[i] && a.valid[i] && b.valid[i])) continue;
    const auto err = [&](const ObjectMotion& m) {
      const Eigen::AngleAxisd d(R_at(t[i]).transpose() * m.R_WO[i]);
      return Eigen::Vector3d(d.angle() * d.axis());
    };
    const Eigen::Vector3d ea = err(a), eb = err(b), ef = err(full);
    saa += ea.squaredNorm();
    sbb += eb.squaredNorm();
    sab += ea.dot(eb);
    sff += ef.squaredNorm();
    sfa += ef.dot(ea);
  }
  const double rho_ab = sab / std::sqrt(saa * sbb), rho_fa = sfa / std::sqrt(sff * saa);
  // Smoothed errors are correlated in time over the 0.3 s window, so ~120 rows hold ~30
  // independent values: |rho| of independent series stays below ~0.35 (2 sigma).
  EXPECT_LT(std::abs(rho_ab), 0.35) << rho_ab;
  EXPECT_GT(rho_fa, 0.5) << rho_fa;
  EXPECT_NEAR(full.orientation_noise_rad, kNoise_deg * M_PI / 180.0, 0.1 * kNoise_deg * M_PI / 180.0);
}

TEST(Motion, InvalidOptionsAreAnInputError) {
  const auto log = pose_log(0.0, 0.0, 4);
  MotionOptions o;
  o.rate_half_window_s = 0.5 * o.half_window_s;  // the rate window must be at least the pose window
  EXPECT_THROW(object_motion(log, o), InputError);
  EXPECT_THROW(object_motion_half(log, 1, o), InputError);
}

// The point acceleration (the robot CoM's, for the dynamic balancing point): a quadratic
// in time is fitted exactly, whatever the timestamps' jitter; a sinusoid's acceleration is
// kept to 1 - (omega w)^2 / 14 (the t^4 term's projection on the quadratic), up to the
// next order, (omega w)^4 / 1000 or so.
TEST(PointAcceleration, AQuadraticIsExactAndASwayIsKeptToTheClosedForm) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  std::vector<double> t, x, y, z;
  for (int i = 0; i < 400; ++i) {
    const double ti = 0.005 * i + jitter(rng);
    t.push_back(ti);
    x.push_back(0.1 + 0.3 * ti + 0.7 * ti * ti);   // a_x = 1.4
    y.push_back(-0.2 * ti * ti);                   // a_y = -0.4
    z.push_back(0.7);
  }
  const PointAcceleration q = point_acceleration(t, x, y, z, 0.05);
  std::size_t valid = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!q.valid[i]) continue;
    ++valid;
    EXPECT_NEAR(q.a[i].x(), 1.4, kExactAcceleration) << i;
    EXPECT_NEAR(q.a[i].y(), -0.4, kExactAcceleration) << i;
    EXPECT_NEAR(q.a[i].z(), 0.0, kExactAcceleration) << i;
    EXPECT_NEAR(q.v[i].x(), 0.3 + 1.4 * t[i], kExactAcceleration) << i;  // the rate, exact too
    EXPECT_NEAR(q.v[i].y(), -0.4 * t[i], kExactAcceleration) << i;
    EXPECT_NEAR(q.p[i].x(), x[i], kExactAcceleration) << i;  // and the value: a quadratic is its own fit
    EXPECT_NEAR(q.p[i].z(), 0.7, kExactAcceleration) << i;
  }
  EXPECT_GT(valid, 380u);  // all but the ends (2 samples a side at least)
  EXPECT_FALSE(q.valid.front());
  EXPECT_FALSE(q.valid.back());

  // A 2 Hz sway of 3 mm on an even 5 ms grid.
  const double w = 2 * M_PI * 2.0, A = 0.003, half = 0.05;
  std::vector<double> ts, s, zero;
  for (int i = 0; i < 400; ++i) ts.push_back(0.005 * i), s.push_back(A * std::sin(w * ts.back())), zero.push_back(0.0);
  const PointAcceleration r = point_acceleration(ts, s, zero, zero, half);
  // The least-squares fit over 21 discrete samples is not the continuous one: 1 % of slack.
  const double kept = 1.0 - std::pow(w * half, 2) / 14.0;
  constexpr double kDiscreteWindow = 0.01;
  for (std::size_t i = 50; i < 350; ++i) {
    const double truth = -w * w * s[i];
    EXPECT_NEAR(r.a[i].x(), kept * truth, kDiscreteWindow * w * w * A) << i;
  }
}

}  // namespace
}  // namespace pivotal::analysis
