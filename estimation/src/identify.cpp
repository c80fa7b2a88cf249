// The only file of Pivotal that includes Ceres.
#include "pivotal/estimation/identify.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

#include "pivotal/models/error.h"

namespace pivotal::estimation {

namespace {

using analysis::ContactMode;
using models::Vertex;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Noise scales never go below these, so that a noise-free synthetic log still has a
// finite weight (its residuals are rounding, ~1e-13).
constexpr double kMinNoiseHandForce_N = 1e-9;
constexpr double kMinNoiseForce_N = 1e-9;
// The gauge residual along null directions: any positive weight leaves the estimable
// quantities unchanged; a small one keeps the solution near the closed form's.
constexpr double kGaugeWeight = 1e-3;

void init_logging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("pivotal");
    FLAGS_minloglevel = 2;  // errors only: Ceres' progress is ours to report
  });
}

template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;

// ---- the Ceres cost functors (autodiff), written from the model, not from the rows ----

// Moment about a contact vertex: c0 - sum u_i x b_i + (R (h - M v_O)) x g, scaled.
struct VertexMoment {
  Eigen::Matrix3d W;  // whitening, times 1 / sigma
  Eigen::Matrix3d R;
  Eigen::Vector3d v_O, c0, u_r, u_l, g;
  template <typename T>
  V3<T> moment(const T* M, const T* h) const {
    const V3<T> hv(h[0] - M[0] * v_O.x(), h[1] - M[0] * v_O.y(), h[2] - M[0] * v_O.z());
    const V3<T> a = R.cast<T>() * hv;
    return c0.cast<T>() + a.cross(g.cast<T>());
  }
  template <typename T>
  bool operator()(const T* M, const T* h, T* r) const {
    Eigen::Map<V3<T>> out(r);
    out = W.cast<T>() * moment(M, h);
    return true;
  }
  template <typename T>
  bool operator()(const T* M, const T* h, const T* br, const T* bl, T* r) const {
    const V3<T> m = moment(M, h) - u_r.cast<T>().cross(Eigen::Map<const V3<T>>(br)) -
                    u_l.cast<T>().cross(Eigen::Map<const V3<T>>(bl));
    Eigen::Map<V3<T>> out(r);
    out = W.cast<T>() * m;
    return true;
  }
};

// Moment about an edge line through a (object-frame a_O, unit direction e), scaled.
struct EdgeMoment {
  Eigen::Matrix3d R;
  Eigen::Vector3d a_O, e, u_r, u_l, g;
  double c0, inv_sigma;
  template <typename T>
  T moment(const T* M, const T* h) const {
    const V3<T> hv(h[0] - M[0] * a_O.x(), h[1] - M[0] * a_O.y(), h[2] - M[0] * a_O.z());
    return T(c0) + e.cast<T>().dot((R.cast<T>() * hv).cross(g.cast<T>()));
  }
  template <typename T>
  bool operator()(const T* M, const T* h, T* r) const {
    r[0] = moment(M, h) * T(inv_sigma);
    return true;
  }
  template <typename T>
  bool operator()(const T* M, const T* h, const T* br, const T* bl, T* r) const {
    const T m = moment(M, h) - e.cast<T>().dot(u_r.cast<T>().cross(Eigen::Map<const V3<T>>(br))) -
                e.cast<T>().dot(u_l.cast<T>().cross(Eigen::Map<const V3<T>>(bl)));
    r[0] = m * T(inv_sigma);
    return true;
  }
};

// Force balance with a force plate: f_o + sum f_i - b_R - b_L + M g, scaled.
struct ForceBalance {
  Eigen::Vector3d s, g;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* M, T* r) const {
    Eigen::Map<V3<T>> out(r);
    out = (s.cast<T>() + g.cast<T>() * M[0]) * T(inv_sigma);
    return true;
  }
  template <typename T>
  bool operator()(const T* M, const T* br, const T* bl, T* r) const {
    Eigen::Map<V3<T>> out(r);
    out =
        (s.cast<T>() + g.cast<T>() * M[0] - Eigen::Map<const V3<T>>(br) - Eigen::Map<const V3<T>>(bl)) * T(inv_sigma);
    return true;
  }
};

struct MassPriorResidual {
  double m0, inv_sigma;
  template <typename T>
  bool operator()(const T* M, T* r) const {
    r[0] = (M[0] - T(m0)) * T(inv_sigma);
    return true;
  }
};

// Weak pull along one null direction n of theta = (M, h, b_R, b_L).
struct Gauge {
  Eigen::Matrix<double, 10, 1> n, theta0;
  template <typename T>
  bool operator()(const T* M, const T* h, const T* br, const T* bl, T* r) const {
    const T* blocks[4] = {M, h, br, bl};
    const int sizes[4] = {1, 3, 3, 3};
    T acc(0.0);
    int k = 0;
    for (int b = 0; b < 4; ++b)
      for (int j = 0; j < sizes[b]; ++j, ++k) acc += T(n[k]) * (blocks[b][j] - T(theta0[k]));
    r[0] = acc * T(kGaugeWeight);
    return true;
  }
};

// ---- the same model as linear rows A theta + c (closed form, identifiability) ----
using Vec10 = Eigen::Matrix<double, 10, 1>;
using Mat10 = Eigen::Matrix<double, 10, 10>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

struct Sample {
  std::size_t index;  // row in the log
  ContactMode mode;
  int vertex = -1;    // Vertex mode
  std::array<int, 2> edge{-1, -1};
  Eigen::Matrix3d R;
  Eigen::Vector3d p_WO, u_r, u_l, f_r, f_l, f_o;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();  // the palms' couples, when logged (rh_t*, lh_t*)
  // The moment point (object frame): the vertex, or a point of the edge line; the floor's
  // logged contact point instead when there is one. Edge mode: the line's direction, world.
  Eigen::Vector3d v_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_W = Eigen::Vector3d::UnitX();
  bool plate = false;
  // Whitening of the moment residual: hand-force noise of covariance s^2 I gives the
  // moment about the contact the covariance s^2 C, C = sum_i [u_i]x [u_i]x^T; W = L^-1
  // with L L^T = C (3 x 3 at a vertex; 1 x 1, e^T C e, on an edge line).
  Eigen::Matrix3d W = Eigen::Matrix3d::Identity();
};

// The hands' moment about the contact: their forces at their points, plus the couples the
// palms exert beside them when the log has them.
Eigen::Vector3d hand_moment(const Sample& s) { return s.u_r.cross(s.f_r) + s.u_l.cross(s.f_l) + s.tau; }

// Keeps C positive definite when both lever arms are (nearly) parallel: 1 mm^2.
constexpr double kLeverRegularisation_m2 = 1e-6;

// Rows (3 for a vertex moment, 1 for an edge moment, 3 for a force balance) of
// r = A theta + c, theta = (M, h, b_R, b_L) (10; the bias columns unused when not estimated).
struct Rows {
  Eigen::Matrix<double, 7, 10> A;
  Eigen::Matrix<double, 7, 1> c;
  int moment_rows = 0, force_rows = 0;
};

Rows rows_of(const Sample& s, const Eigen::Vector3d& g) {
  Rows r;
  r.A.setZero();
  r.c.setZero();
  const Eigen::Matrix3d G = skew(g);  // a x g = -g x a = -G a
  if (s.mode == ContactMode::Vertex) {
    const Eigen::Vector3d& v_O = s.v_O;
    r.A.block<3, 1>(0, 0) = G * (s.R * v_O);   // -M (R v_O) x g
    r.A.block<3, 3>(0, 1) = -G * s.R;          // (R h) x g
    r.A.block<3, 3>(0, 4) = -skew(s.u_r);      // -u_r x b_r
    r.A.block<3, 3>(0, 7) = -skew(s.u_l);
    r.c.head<3>() = hand_moment(s);
    r.A.topRows<3>() = s.W * r.A.topRows<3>();
    r.c.head<3>() = s.W * r.c.head<3>();
    r.moment_rows = 3;
  } else {
    const Eigen::Vector3d& a_O = s.v_O;
    const Eigen::RowVector3d e = s.e_W.transpose();
    r.A.block<1, 1>(0, 0) = e * G * (s.R * a_O);
    r.A.block<1, 3>(0, 1) = -e * G * s.R;
    r.A.block<1, 3>(0, 4) = -e * skew(s.u_r);
    r.A.block<1, 3>(0, 7) = -e * skew(s.u_l);
    r.c(0) = e * (hand_moment(s));
    r.A.row(0) *= s.W(0, 0);
    r.c(0) *= s.W(0, 0);
    r.moment_rows = 1;
  }
  if (s.plate) {
    const int k = r.moment_rows;
    r.A.block<3, 1>(k, 0) = g;
    r.A.block<3, 3>(k, 4) = -Eigen::Matrix3d::Identity();
    r.A.block<3, 3>(k, 7) = -Eigen::Matrix3d::Identity();
    r.c.segment<3>(k) = s.f_o + s.f_r + s.f_l;
    r.force_rows = 3;
  }
  return r;
}

double mad_sigma(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double med = *mid;
  for (double& x : v) x = std::abs(x - med);
  std::nth_element(v.begin(), mid, v.end());
  return 1.4826 * *mid;  // Gaussian consistency factor
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
  return out;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string IdentifyOptions::validate() const {
  if (mass_prior && !(mass_prior->sigma_kg > 0.0 && mass_prior->mass_kg > 0.0))
    return "the mass prior needs a positive mass and a positive sigma";
  if (!(huber_k > 0.0) || !(outlier_sigma > 0.0) || !(null_space_tolerance > 0.0)) return "tolerances must be positive";
  if (threads < 1) return "threads must be at least 1";
  if (!(max_angular_acceleration_radps2 >= 0.0)) return "the angular acceleration limit must be 0 (off) or positive";
  return {};
}

std::vector<std::string> identify_required_columns() {
  std::vector<std::string> r = models::kObjectPoseColumns;
  r.insert(r.end(), models::kHandPointColumns.begin(), models::kHandPointColumns.end());
  r.insert(r.end(), models::kHandForceColumns.begin(), models::kHandForceColumns.end());
  return r;
}

IdentifySummary identify_object(const models::Trace& log, const models::Scenario& sc, const IdentifyOptions& opt) {
  init_logging();
  using Clock = std::chrono::steady_clock;
  auto mark = Clock::now();
  const auto lap = [&mark] {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - mark).count();
    mark = now;
    return s;
  };
  IdentifySummary out;
  const models::BoxObject& box = sc.object;
  const Eigen::Vector3d g(0, 0, -opt.gravity_mps2);
  out.floor_force_logged = models::has_column_group(log, models::kFloorForceColumns, "floor force");
  const std::size_t n = log.rows();
  out.samples_total = n;
  out.t_s = log.column("t");
  out.contact.assign(n, static_cast<int>(ContactMode::Airborne));
  out.used.assign(n, false);
  out.outlier.assign(n, false);
  out.residual.assign(n, kNaN);
  out.residual_closed_form.assign(n, kNaN);

  // ---- which samples the equations hold for ----
  const auto col = [&](const char* c) { return log.column(c).data(); };
  const models::ObjectPoseColumns pose(log);
  const double *rx = col("rh_x"), *ry = col("rh_y"), *rz = col("rh_z"), *lx = col("lh_x"), *ly = col("lh_y"),
               *lz = col("lh_z");
  const double *rfx = col("rh_fx"), *rfy = col("rh_fy"), *rfz = col("rh_fz"), *lfx = col("lh_fx"), *lfy = col("lh_fy"),
               *lfz = col("lh_fz");
  const double* fo[3] = {nullptr, nullptr, nullptr};
  if (out.floor_force_logged) {
    fo[0] = col("fo_fx");
    fo[1] = col("fo_fy");
    fo[2] = col("fo_fz");
  }
  // The palms' couples (the simulator logs them; a wrist F/T sensor gives them too).
  out.hand_couples_logged = true;
  for (const char* c : {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"}) out.hand_couples_logged &= log.has(c);
  const double* tq[6] = {};
  if (out.hand_couples_logged) {
    const char* names[6] = {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"};
    for (int k = 0; k < 6; ++k) tq[k] = col(names[k]);
  }
  // The object's angular acceleration at each sample (world), from central differences of
  // its rotation: omega on each interval, then its rate between interval midpoints.
  std::vector<double> alpha(n, 0.0);
  if (opt.max_angular_acceleration_radps2 > 0.0 && n >= 3) {
    const auto& t = log.column("t");
    std::vector<Eigen::Vector3d> omega(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Eigen::AngleAxisd d(Eigen::Matrix3d(pose.R_WO(i + 1) * pose.R_WO(i).transpose()));
      omega[i] = d.angle() * d.axis() / (t[i + 1] - t[i]);
    }
    for (std::size_t i = 1; i + 1 < n; ++i) alpha[i] = (omega[i] - omega[i - 1]).norm() / (0.5 * (t[i + 1] - t[i - 1]));
    alpha[0] = alpha[1];
    alpha[n - 1] = alpha[n - 2];
  }
  // The floor reaction's point of application (the simulator's vtx_*; a force plate's
  // centre of pressure).
  out.contact_point_logged = log.has("vtx_x") && log.has("vtx_y") && log.has("vtx_z");
  const double *cpx = out.contact_point_logged ? col("vtx_x") : nullptr, *cpy = out.contact_point_logged ? col("vtx_y") : nullptr,
               *cpz = out.contact_point_logged ? col("vtx_z") : nullptr;
  std::vector<Sample> samples;
  samples.reserve(n);
  std::map<int, std::size_t> vertex_samples;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d R = pose.R_WO(i);
    const Eigen::Vector3d p = pose.p_WO(i);
    const analysis::ContactState cs = analysis::classify_contact(box, R, p, opt.contact);
    out.contact[i] = static_cast<int>(cs.mode);
    switch (cs.mode) {
      case ContactMode::Face: ++out.excluded_face; continue;
      case ContactMode::Airborne: ++out.excluded_airborne; continue;
      case ContactMode::Penetrating: ++out.excluded_penetrating; continue;
      default: break;
    }
    if (opt.max_angular_acceleration_radps2 > 0.0 && alpha[i] > opt.max_angular_acceleration_radps2) {
      ++out.excluded_dynamic;
      continue;
    }
    Sample s;
    s.index = i;
    s.mode = cs.mode;
    s.vertex = cs.vertex;
    s.edge = cs.edge;
    s.R = R;
    s.p_WO = p;
    const int anchor = cs.mode == ContactMode::Vertex ? cs.vertex : cs.edge[0];
    s.v_O = models::vertex_position_O(box, static_cast<Vertex>(anchor));
    if (cs.mode == ContactMode::Edge)
      s.e_W = (R * (models::vertex_position_O(box, static_cast<Vertex>(cs.edge[1])) - s.v_O)).normalized();
    // Moments about where the floor's reaction acts when the log says so (on an edge, about
    // the parallel line through it): a rounded corner touches beside its geometric vertex
    // (2.8 mm for the simulated corner spheres).
    if (out.contact_point_logged)
      s.v_O = R.transpose() * (Eigen::Vector3d(cpx[i], cpy[i], cpz[i]) - p);
    const Eigen::Vector3d v = p + R * s.v_O;
    s.u_r = Eigen::Vector3d(rx[i], ry[i], rz[i]) - v;
    s.u_l = Eigen::Vector3d(lx[i], ly[i], lz[i]) - v;
    s.f_r = {rfx[i], rfy[i], rfz[i]};
    s.f_l = {lfx[i], lfy[i], lfz[i]};
    if (out.hand_couples_logged) s.tau = Eigen::Vector3d(tq[0][i] + tq[3][i], tq[1][i] + tq[4][i], tq[2][i] + tq[5][i]);
    if (out.floor_force_logged) {
      s.plate = true;
      s.f_o = {fo[0][i], fo[1][i], fo[2][i]};
    }
    const Eigen::Matrix3d C = skew(s.u_r) * skew(s.u_r).transpose() + skew(s.u_l) * skew(s.u_l).transpose() +
                              kLeverRegularisation_m2 * Eigen::Matrix3d::Identity();
    if (cs.mode == ContactMode::Vertex) {
      s.W = Eigen::Matrix3d(C.llt().matrixL()).inverse();
    } else {
      s.W = Eigen::Matrix3d::Identity() / std::sqrt(s.e_W.dot(C * s.e_W));
    }
    if (cs.mode == ContactMode::Vertex) {
      ++out.samples_vertex;
      ++vertex_samples[cs.vertex];
    } else {
      ++out.samples_edge;
    }
    out.used[i] = true;
    samples.push_back(s);
  }
  out.samples_used = samples.size();
  if (samples.size() < opt.min_samples)
    throw InputError(log.source, 0, 0,
                     "only " + std::to_string(samples.size()) + " of " + std::to_string(n) +
                         " samples have the object on a single vertex or an edge (expected at least " +
                         std::to_string(opt.min_samples) + "; face-contact samples: " +
                         std::to_string(out.excluded_face) + ", airborne: " + std::to_string(out.excluded_airborne) +
                         ", below the floor: " + std::to_string(out.excluded_penetrating) +
                         (opt.max_angular_acceleration_radps2 > 0.0
                              ? ", accelerating too fast for the quasi-static balance: " + std::to_string(out.excluded_dynamic)
                              : std::string()) +
                         ")");

  out.timing.select_s = lap();
  const int p = opt.estimate_hand_bias ? 10 : 4;  // parameters used, of theta's 10

  // ---- closed form: weighted linear least squares, two passes for the noise scales ----
  double sigma_m = 1.0, sigma_f = 1.0;
  Vec10 theta = Vec10::Zero();
  Mat10 AtA;
  Vec10 null_basis[10];
  int null_dim = 0;
  Eigen::VectorXd singular;
  Mat10 pinv = Mat10::Zero();
  const auto solve_pass = [&] {
    AtA.setZero();
    Vec10 Atb = Vec10::Zero();
    for (const auto& s : samples) {
      Rows r = rows_of(s, g);
      const int m = r.moment_rows, f = r.force_rows;
      r.A.topRows(m) /= sigma_m;
      r.c.head(m) /= sigma_m;
      r.A.middleRows(m, f) /= sigma_f;
      r.c.segment(m, f) /= sigma_f;
      const auto A = r.A.topRows(m + f);
      AtA.noalias() += A.transpose() * A;
      Atb.noalias() -= A.transpose() * r.c.head(m + f);
    }
    if (opt.mass_prior) {
      AtA(0, 0) += 1.0 / (opt.mass_prior->sigma_kg * opt.mass_prior->sigma_kg);
      Atb(0) += opt.mass_prior->mass_kg / (opt.mass_prior->sigma_kg * opt.mass_prior->sigma_kg);
    }
    // Column scaling, then the eigen-decomposition of the scaled normal matrix: its
    // eigenvalues are the squared singular values of the scaled Jacobian.
    const Eigen::MatrixXd S0 = AtA.topLeftCorner(p, p);
    Eigen::VectorXd D(p);
    for (int j = 0; j < p; ++j) D(j) = S0(j, j) > 0.0 ? 1.0 / std::sqrt(S0(j, j)) : 1.0;
    const Eigen::MatrixXd S = D.asDiagonal() * S0 * D.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(0.0);
    const double lmax = lam.maxCoeff();
    singular = lam.reverse().cwiseSqrt();
    null_dim = 0;
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(p, p);
    const double cut = opt.null_space_tolerance * opt.null_space_tolerance * lmax;
    for (int k = 0; k < p; ++k) {
      const Eigen::VectorXd vk = es.eigenvectors().col(k);
      if (lam(k) <= cut) {
        Vec10 nv = Vec10::Zero();
        nv.head(p) = D.asDiagonal() * vk;
        null_basis[null_dim++] = nv.normalized();
      } else {
        P += vk * vk.transpose() / lam(k);
      }
    }
    pinv.setZero();
    pinv.topLeftCorner(p, p) = D.asDiagonal() * P * D.asDiagonal();
    theta.setZero();
    theta.head(p) = pinv.topLeftCorner(p, p) * Atb.head(p);
  };
  const auto residual_components = [&](const Vec10& th, std::vector<double>& mom, std::vector<double>& frc,
                                       std::vector<double>* norms) {
    mom.clear();
    frc.clear();
    for (const auto& s : samples) {
      const Rows r = rows_of(s, g);
      const int m = r.moment_rows, f = r.force_rows;
      const Eigen::VectorXd res = r.A.topRows(m + f) * th + r.c.head(m + f);
      for (int k = 0; k < m; ++k) mom.push_back(res(k));
      for (int k = 0; k < f; ++k) frc.push_back(res(m + k));
      if (norms) {
        const double nm = std::sqrt(res.head(m).squaredNorm() / (sigma_m * sigma_m) +
                                    (f ? res.segment(m, f).squaredNorm() / (sigma_f * sigma_f) : 0.0));
        (*norms)[s.index] = nm;
      }
    }
  };
  solve_pass();
  std::vector<double> mom, frc;
  residual_components(theta, mom, frc, nullptr);
  sigma_m = std::max(mad_sigma(mom), kMinNoiseHandForce_N);
  sigma_f = frc.empty() ? 1.0 : std::max(mad_sigma(frc), kMinNoiseForce_N);
  solve_pass();
  out.noise_hand_force_N = sigma_m;
  out.noise_force_N = out.floor_force_logged ? sigma_f : 0.0;
  const Vec10 theta_cf = theta;
  const Mat10 cov_cf = pinv;  // unit-variance scaled rows: (A^T A)^+ is the covariance
  residual_components(theta_cf, mom, frc, &out.residual_closed_form);
  out.singular_values.assign(singular.data(), singular.data() + singular.size());
  out.null_space_dimension = null_dim;

  out.timing.closed_form_s = lap();

  // ---- Ceres: the robust fit from the closed form ----
  double M = theta_cf(0);
  double h[3] = {theta_cf(1), theta_cf(2), theta_cf(3)};
  double br[3] = {theta_cf(4), theta_cf(5), theta_cf(6)}, bl[3] = {theta_cf(7), theta_cf(8), theta_cf(9)};
  ceres::Problem::Options popt;
  popt.enable_fast_removal = false;
  ceres::Problem problem(popt);
  ceres::LossFunction* loss_m = new ceres::HuberLoss(opt.huber_k);
  ceres::LossFunction* loss_f = new ceres::HuberLoss(opt.huber_k);
  const bool bias = opt.estimate_hand_bias;
  for (const auto& s : samples) {
    if (s.mode == ContactMode::Vertex) {
      VertexMoment* f = new VertexMoment{s.W / sigma_m, s.R, s.v_O,
                                         hand_moment(s), s.u_r, s.u_l, g};
      if (bias)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<VertexMoment, 3, 1, 3, 3, 3>(f), loss_m, &M, h, br, bl);
      else
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<VertexMoment, 3, 1, 3>(f), loss_m, &M, h);
    } else {
      EdgeMoment* f = new EdgeMoment{s.R, s.v_O, s.e_W, s.u_r, s.u_l, g, s.e_W.dot(hand_moment(s)),
                                     s.W(0, 0) / sigma_m};
      if (bias)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeMoment, 1, 1, 3, 3, 3>(f), loss_m, &M, h, br, bl);
      else
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeMoment, 1, 1, 3>(f), loss_m, &M, h);
    }
    if (s.plate) {
      ForceBalance* f = new ForceBalance{s.f_o + s.f_r + s.f_l, g, 1.0 / sigma_f};
      if (bias)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ForceBalance, 3, 1, 3, 3>(f), loss_f, &M, br, bl);
      else
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ForceBalance, 3, 1>(f), loss_f, &M);
    }
  }
  if (opt.mass_prior)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MassPriorResidual, 1, 1>(
                                 new MassPriorResidual{opt.mass_prior->mass_kg, 1.0 / opt.mass_prior->sigma_kg}),
                             nullptr, &M);
  for (int k = 0; k < null_dim; ++k) {
    if (!bias) {  // the gauge residual spans all of theta; the bias blocks stay fixed at zero
      problem.AddParameterBlock(br, 3);
      problem.AddParameterBlock(bl, 3);
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Gauge, 1, 1, 3, 3, 3>(new Gauge{null_basis[k], theta_cf}),
                             nullptr, &M, h, br, bl);
  }
  if (!bias && problem.HasParameterBlock(br)) {
    problem.SetParameterBlockConstant(br);
    problem.SetParameterBlockConstant(bl);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.num_threads = opt.threads;
  so.max_num_iterations = 100;
  // The estimates are needed to a small fraction of their standard deviation, which is
  // ~1e-3 relative at best: relative changes of 1e-10 are far below it.
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.solver_message = summary.message;
  if (!summary.IsSolutionUsable() || !std::isfinite(M))
    throw NumericalError("the robust fit failed: " + summary.message);

  out.timing.ceres_solve_s = lap();

  // ceres::Covariance of the blocks (full rank thanks to the gauge residuals).
  ceres::Covariance::Options copt;
  copt.num_threads = opt.threads;
  // Dense SVD measured faster than SPARSE_QR for these tall, 4-column Jacobians (177 vs
  // 258 ms at 1e5 samples); the gauge residuals keep it full rank.
  copt.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(copt);
  std::vector<const double*> blocks = {&M, h};
  if (bias) blocks.insert(blocks.end(), {br, bl});
  std::vector<std::pair<const double*, const double*>> pairs;
  for (auto* a : blocks)
    for (auto* b : blocks) pairs.emplace_back(a, b);
  Mat10 cov = Mat10::Zero();
  if (!covariance.Compute(pairs, &problem))
    throw NumericalError("the covariance of the robust fit could not be computed (the problem is rank deficient)");
  {
    const int offs[4] = {0, 1, 4, 7}, sizes[4] = {1, 3, 3, 3};
    for (std::size_t a = 0; a < blocks.size(); ++a)
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> C(sizes[a], sizes[b]);
        covariance.GetCovarianceBlock(blocks[a], blocks[b], C.data());
        cov.block(offs[a], offs[b], sizes[a], sizes[b]) = C;
      }
  }
  out.timing.covariance_s = lap();
  Vec10 theta_r = Vec10::Zero();
  theta_r << M, h[0], h[1], h[2], br[0], br[1], br[2], bl[0], bl[1], bl[2];
  if (!bias) theta_r.tail<6>().setZero();
  residual_components(theta_r, mom, frc, &out.residual);
  {
    double ss = 0;
    std::size_t k = 0;
    for (double r : mom) {
      ss += r * r;
      ++k;
    }
    out.residual_rms = k ? std::sqrt(ss / static_cast<double>(k)) : 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (out.used[i] && out.residual[i] > opt.outlier_sigma) {
        out.outlier[i] = true;
        ++out.outliers;
      }
  }

  // ---- the reported quantities, their standard deviations and identifiability ----
  std::vector<std::string> vertex_names;
  for (const auto& [v, k] : vertex_samples) vertex_names.emplace_back(models::to_string(static_cast<Vertex>(v)));
  const auto in_null = [&](const Vec10& grad) {
    const double gn = grad.norm();
    if (gn == 0.0) return false;
    for (int k = 0; k < null_dim; ++k)
      if (std::abs(grad.dot(null_basis[k])) > opt.null_space_tolerance * 1e3 * gn) return true;
    return false;
  };
  std::string mass_sources;
  {
    std::vector<std::string> src;
    if (vertex_samples.size() >= 2) src.push_back("the moment balances about " + std::to_string(vertex_samples.size()) +
                                                  " pivot vertices (" + join(vertex_names) + ")");
    if (out.floor_force_logged) src.push_back("the force plate's vertical balance");
    if (opt.mass_prior) src.push_back("the prior " + fmt(opt.mass_prior->mass_kg) + " +- " + fmt(opt.mass_prior->sigma_kg) + " kg");
    mass_sources = join(src);
  }
  const std::string mass_missing = bias ?
      std::string("with the hand-sensor biases estimated, a constant vertical bias at a grasp point fixed on the object "
                  "is indistinguishable from mass at that point: the mass needs a prior (--mass-prior)") :
      "the log pivots on " + (vertex_names.empty() ? std::string("no single vertex") : join(vertex_names)) +
      (vertex_names.size() == 1 ? " only" : "") +
      ", with no force plate (fo_*) and no --mass-prior: the moment balance about one vertex determines M (c - v), "
      "not M and c apart (the direction dM = 1, d(Mc) = v leaves it unchanged). A second pivot vertex, a force plate "
      "or a prior determines M";

  const auto fill = [&](Solution& sol, const Vec10& th, const Mat10& C) {
    Vec10 gm = Vec10::Zero();
    gm(0) = 1.0;
    sol.mass.identifiable = !in_null(gm);
    sol.mass.std = std::sqrt(std::max(0.0, C(0, 0)));
    if (sol.mass.identifiable) {
      sol.mass.value = th(0);
      sol.mass.reason = "determined by " + mass_sources;
    } else {
      sol.mass.reason = mass_missing;
    }
    // c = h / M (delta method for the covariance).
    sol.com.identifiable = true;
    for (int k = 0; k < 3; ++k) {
      Vec10 gc = Vec10::Zero();
      gc(0) = -th(1 + k) / (th(0) * th(0));
      gc(1 + k) = 1.0 / th(0);
      const bool ok = !in_null(gc) && th(0) > 0.0;
      sol.com.component_identifiable[static_cast<std::size_t>(k)] = ok;
      sol.com.std[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, double(gc.transpose() * C * gc)));
      if (ok) sol.com.value[static_cast<std::size_t>(k)] = th(1 + k) / th(0);
      sol.com.identifiable = sol.com.identifiable && ok;
    }
    sol.com.reason = sol.com.identifiable ? "c = (M c) / M, both determined" : "needs the mass: " + mass_missing;
    sol.first_moments.clear();
    for (const auto& [v, count] : vertex_samples) {
      FirstMoment fm;
      fm.vertex = static_cast<Vertex>(v);
      fm.samples = count;
      const Eigen::Vector3d v_O = models::vertex_position_O(box, fm.vertex);
      fm.value.identifiable = true;
      for (int k = 0; k < 3; ++k) {
        Vec10 gf = Vec10::Zero();
        gf(0) = -v_O(k);
        gf(1 + k) = 1.0;
        const bool ok = !in_null(gf);
        fm.value.component_identifiable[static_cast<std::size_t>(k)] = ok;
        fm.value.std[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, double(gf.transpose() * C * gf)));
        if (ok) fm.value.value[static_cast<std::size_t>(k)] = th(1 + k) - th(0) * v_O(k);
        fm.value.identifiable = fm.value.identifiable && ok;
      }
      fm.value.reason = fm.value.identifiable
                            ? "the moment balance about " + std::string(models::to_string(fm.vertex)) + " over " +
                                  std::to_string(count) + " samples"
                            : "a component leaves no moment about " + std::string(models::to_string(fm.vertex)) +
                                  " in this log (the object was not turned enough about it)";
      sol.first_moments.push_back(fm);
    }
    if (bias) {
      for (int hnd = 0; hnd < 2; ++hnd) {
        VectorEstimate b;
        b.identifiable = true;
        for (int k = 0; k < 3; ++k) {
          Vec10 gb = Vec10::Zero();
          gb(4 + 3 * hnd + k) = 1.0;
          const bool ok = !in_null(gb);
          b.component_identifiable[static_cast<std::size_t>(k)] = ok;
          b.std[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, C(4 + 3 * hnd + k, 4 + 3 * hnd + k)));
          if (ok) b.value[static_cast<std::size_t>(k)] = th(4 + 3 * hnd + k);
          b.identifiable = b.identifiable && ok;
        }
        b.reason = b.identifiable ? "the hand moments over the log's varying lever arms"
                                  : "a component is confounded with the mass or the other hand's bias in this log";
        (hnd == 0 ? sol.bias_right : sol.bias_left) = b;
      }
    }
  };
  fill(out.robust, theta_r, cov);
  fill(out.closed_form, theta_cf, cov_cf);
  {
    std::ostringstream s;
    if (null_dim == 0) {
      s << "full rank: every parameter is determined";
    } else {
      s << null_dim << " null direction" << (null_dim > 1 ? "s" : "") << " of (M, Mc";
      if (bias) s << ", b_R, b_L";
      s << "):";
      for (int k = 0; k < null_dim; ++k) {
        s << " [";
        for (int j = 0; j < p; ++j) s << (j ? ", " : "") << std::round(null_basis[k](j) * 1e4) / 1e4;
        s << "]";
      }
    }
    out.null_space_note = s.str();
  }
  out.checks.push_back(make_check("robust fit converged", out.converged ? 1.0 : 0.0, Check::Relation::AtLeast, 1.0, "",
                                  out.solver_message));
  return out;
}

}  // namespace pivotal::estimation
