// The only file of Pivotal that includes Ceres.
#include "pivotal/estimation/identify.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "pivotal/analysis/tare.h"
#include "pivotal/models/check_macros.h"
#include "pivotal/models/error.h"
#include "pivotal/models/interrupt.h"
#include "pivotal/models/memory.h"
#include "sliding_median.h"
#include "pivotal/models/trace_schema.h"
#include "pivotal/models/trace_segments.h"

namespace pivotal::estimation {

namespace {

using analysis::ContactMode;
using models::Vertex;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Noise scales never go below these, so that a noise-free synthetic log still has a
// finite weight (its residuals are rounding, ~1e-13).
constexpr double kMinNoise_N = 1e-9;
// Keeps the moment covariance positive definite when both lever arms are (nearly)
// parallel: 1 mm^2.
constexpr double kLeverRegularisation_m2 = 1e-6;
// No wrist sensor of a humanoid reads 10 kN: beyond it a value is a spike whatever the
// running median says (and its square is still far from overflow).
constexpr double kMaxPlausibleForce_N = 1e4;
// Weak priors that keep every direction of theta finite: the mass within 5 nominal
// masses, the first moment h = M c within 5 nominal masses times 5 object sizes, a
// hand-sensor bias within 50 N. A direction that only they determine has sigma far
// above the identifiability threshold (half the physical scale).
constexpr double kWeakMassPriorShare = 5.0;
constexpr double kWeakComPriorSizes = 5.0;
constexpr double kWeakBiasPrior_N = 50.0;
// IRLS: Huber passes from the cleaned least squares, then Tukey passes; converged when
// theta changes by less than this relative to its physical scale.
constexpr int kHuberPasses = 4, kTukeyPasses = 4, kMaxExtraPasses = 16;
// Closed form: passes until the linearisation settles (three sufficed before the damping;
// a damped flip needs more). A step reversing the last one (cosine below -kReversal) is halved.
constexpr int kMaxClosedFormPasses = 12;
constexpr double kReversal = 0.5;
constexpr double kConvergence = 1e-5;  // 30 mg mm on the paper box (3.6e-5 kg m): far below any sigma
// The lift the advice proposes: half a second, a few hundred samples at a logger's rate.
constexpr double kLiftAdvice_s = 0.5;
// Autocorrelation of the residuals: summed over the initial positive sequence, at most
// this many lags (samples).
constexpr std::size_t kMaxAutocorrelationLag = 2000;

// The 97.5 % quantile of Student's t with `dof` degrees of freedom (table to 30, then
// the Cornish-Fisher expansion about the normal's 1.959964, good to 1e-4 beyond 30).
double student_t_975(int dof) {
  static const double table[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                   2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                   2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959964, v = static_cast<double>(dof);
  return z + (z * z * z + z) / (4 * v) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

void init_logging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("pivotal");
    // Nothing of glog's on stderr (issue 14: Ceres' "E... covariance_impl.cc:772]" lines
    // before ours): what Ceres reports, a failed covariance among it, reaches the user
    // through the summary (a null with its reason), never through glog. FATAL stays: it is
    // a broken invariant inside Ceres, and aborts.
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
  });
}


Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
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
  s.precision(4);
  s << v;
  return s.str();
}

// Contact features, each with its own offset of the floor reaction when no contact point
// is logged: the four vertices (models::Vertex order), then the four edges.
constexpr int kFeatures = 8;
constexpr std::array<std::array<int, 2>, 4> kEdges = {{{0, 1}, {2, 3}, {0, 2}, {1, 3}}};  // near, far, right, left
int edge_feature(const std::array<int, 2>& e) {
  for (int k = 0; k < 4; ++k)
    if (kEdges[static_cast<std::size_t>(k)] == e) return 4 + k;
  return -1;
}
std::string feature_name(int f) {
  if (f < 4) return std::string(models::to_string(static_cast<Vertex>(f)));
  const auto& e = kEdges[static_cast<std::size_t>(f - 4)];
  return "edge " + std::string(models::to_string(static_cast<Vertex>(e[0]))) + "/" +
         std::string(models::to_string(static_cast<Vertex>(e[1])));
}

// Small dynamic-size matrices (a sample's 1-3 moment rows) with fixed storage: no heap.
using Mat3Max = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
using Vec6Max = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// One usable sample: the smoothed pose and motion, the moment point, the forces.
struct Sample {
  std::size_t index = 0;
  double t = 0.0;
  int rows = 0;                       // moment rows: 3 (point), 2 (horizontal about a CoP), 1 (edge line), 0
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();  // first `rows` rows: the projection of the moment
  // Which rows hold before the palms' unlogged torsions are left out: the moment about a
  // point (3), its horizontal part (about a CoP on an edge or face: 2), the edge line's (1).
  enum class Rows { Point, Horizontal, EdgeLine, None } base = Rows::Point;
  // Object axes about which a palm's torsion acts unlogged (bit k: axis k, the normal of the
  // face a touching hand is on), left out of the moment rows (set_geometry).
  unsigned torsion_axes = 0;
  int feature = -1;                   // contact feature with an offset parameter, or -1
  int vertex = -1;                    // Vertex mode: which (first moments)
  Eigen::Matrix3d R;
  Eigen::Vector3d p_WO, w, al, a;
  Eigen::Vector3d v;                  // moment point, world
  Eigen::Vector3d u_r, u_l, f_r, f_l, tau = Eigen::Vector3d::Zero();
  // The moment point in O unless it is a logged world point, an edge's direction in O, and
  // whether the origin's acceleration follows from the rotation about the fixed contact.
  bool v_in_O = false, rigid = false;
  Eigen::Vector3d v_O = Eigen::Vector3d::Zero(), e_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_r = Eigen::Vector3d::Zero(), p_l = Eigen::Vector3d::Zero();
  bool plate = false;
  Eigen::Vector3d f_o = Eigen::Vector3d::Zero();
  Eigen::Matrix3d W = Eigen::Matrix3d::Identity();  // whitening of the projected moment rows (rows x rows)
  double weight = 1.0;                // robust weight
};

// Parameter layout: M, h (3), then the biases (6) when estimated, then 3 per feature.
struct Layout {
  int p = 4;
  int bias = -1;
  std::array<int, kFeatures> feature{};
};

// The current estimate the linearisation holds fixed within one pass: the mass and CoM
// for the inertia about the origin, and the floor reaction for the offsets' moments.
struct Linearisation {
  double M = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_r = Eigen::Vector3d::Zero(), b_l = Eigen::Vector3d::Zero();
  Eigen::Matrix3d J_unit_c = Eigen::Matrix3d::Zero();  // uniform box about its CoM, per kg, object frame
};

// The rows of one sample, r = A theta + c (A in local columns: M, h, b_r, b_l, delta),
// scaled by the noise scales (moment rows: 1 / sigma_m after whitening; force rows: 1 / sigma_f).
struct Rows {
  Eigen::Matrix<double, 6, 13> A;
  Eigen::Matrix<double, 6, 1> c;
  int m = 0, f = 0;
};

// What the passes need of a usable sample: its rows' parts that no pass changes (the
// moment rows' regressors premultiplied by the whitening W P, noise scale 1) and what the
// linearisation point enters through. Computed once per sample, not once per pass; the
// setup's Sample is not kept (a smaller record: fewer pages to fault in on a long log).
struct Fit {
  std::size_t index = 0;
  double t = 0.0;
  int rows = 0, feature = -1;
  bool plate = false;
  double weight = 1.0;             // robust weight
  Eigen::Matrix<double, 3, 4> WA;  // W P [-r0 x ag, [ag]x R - [r0]x K]
  Eigen::Vector3d Wc;              // W P (u_r x f_r + u_l x f_l + tau)
  Eigen::Matrix3d WR;              // W P R: the inertial moment and the offsets' columns act through it
  Eigen::Vector3d al_B, w_B;       // the rates in O (zero without dynamics)
  // Without a force plate, what the offsets' floor force f_o = M ag + K h - f_r - f_l
  // (+ biases) is made of, in O: K_B = R^T K, ag_B, fs_B = R^T (f_r + f_l); with one, K and
  // ag (world) for its force rows, R^T f_o, and c_f = f_o + f_r + f_l.
  Eigen::Matrix3d KK;              // K_B, or K with a plate (K h = alpha x R h + w x (w x R h))
  Eigen::Vector3d agg, fB0, c_f;   // ag_B or ag; fs_B or R^T f_o; c_f
};
// The hand-bias columns, kept only when the biases are estimated.
struct BiasCols {
  Eigen::Matrix<double, 3, 6> WU;  // W P [-[u_r]x, -[u_l]x]
  Eigen::Matrix3d Rt;              // R^T: the biases in the offsets' f_o
};

Fit fit_of(const Sample& s, const Eigen::Vector3d& g, bool dynamics, BiasCols* bias) {
  Fit x;
  x.index = s.index;
  x.t = s.t;
  x.rows = s.rows;
  x.feature = s.feature;
  x.plate = s.plate;
  x.weight = s.weight;
  const Eigen::Vector3d w = dynamics ? s.w : Eigen::Vector3d::Zero();
  const Eigen::Vector3d al = dynamics ? s.al : Eigen::Vector3d::Zero();
  const Eigen::Vector3d ag = (dynamics ? s.a : Eigen::Vector3d::Zero()) - g;
  const Eigen::Matrix3d Sw = skew(w);
  const Eigen::Matrix3d K = (skew(al) + Sw * Sw) * s.R;
  x.al_B = s.R.transpose() * al;
  x.w_B = s.R.transpose() * w;
  if (s.plate) {
    x.KK = K;
    x.agg = ag;
    x.fB0 = s.R.transpose() * s.f_o;
    x.c_f = s.f_o + s.f_r + s.f_l;
  } else {
    x.KK = s.R.transpose() * K;
    x.agg = s.R.transpose() * ag;
    x.fB0 = s.R.transpose() * (s.f_r + s.f_l);
    x.c_f.setZero();
  }
  x.WA.setZero();
  x.Wc.setZero();
  x.WR.setZero();
  if (bias) {
    bias->WU.setZero();
    bias->Rt = s.R.transpose();
  }
  if (s.rows > 0) {
    const int k = s.rows;
    const Eigen::Vector3d r0 = s.p_WO - s.v;
    Eigen::Matrix<double, 3, 4> A;
    A.col(0) = -r0.cross(ag);
    A.block<3, 3>(0, 1) = skew(ag) * s.R - skew(r0) * K;
    const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 3, 3> WP = s.W.topLeftCorner(k, k) * s.P.topRows(k);
    x.WA.topRows(k) = WP * A;
    x.Wc.head(k) = WP * (s.u_r.cross(s.f_r) + s.u_l.cross(s.f_l) + s.tau);
    x.WR.topRows(k) = WP * s.R;
    if (bias) {
      Eigen::Matrix<double, 3, 6> U;
      U << -skew(s.u_r), -skew(s.u_l);
      bias->WU.topRows(k) = WP * U;
    }
  }
  return x;
}

// The inertia about the origin per kg of mass, object frame: the uniform box about the
// current CoM shifted to the origin (parallel axes). Fixed within a pass.
Eigen::Matrix3d inertia_O(const Linearisation& lin) {
  const Eigen::Vector3d c_O = lin.M > 0 ? Eigen::Vector3d(lin.h / lin.M) : Eigen::Vector3d::Zero();
  return lin.J_unit_c + (c_O.squaredNorm() * Eigen::Matrix3d::Identity() - c_O * c_O.transpose());
}

// The rows of a sample at the linearisation point, from its fixed part. The inertial
// moment J_W alpha + w x (J_W w), J_W = R J_O R^T, is R (J_O al_B + w_B x (J_O w_B)); an
// offset's columns -[f_o]x R are -R [R^T f_o]x.
Rows rows_of(const Fit& s, const BiasCols* bias, const Linearisation& lin, const Eigen::Matrix3d& J_O,
             double sigma_m, double sigma_f) {
  // Only the rows in use are written, and of them the columns that can be parameters
  // (the bias columns only when the biases are estimated); the rest is never read.
  Rows r;
  if (s.rows > 0) {
    const int k = s.rows;
    const Eigen::Vector3d gB = J_O * s.al_B + s.w_B.cross(J_O * s.w_B);
    r.A.block(0, 0, k, 1) = (s.WA.block(0, 0, k, 1) - s.WR.topRows(k) * gB) / sigma_m;
    r.A.block(0, 1, k, 3) = s.WA.block(0, 1, k, 3) / sigma_m;
    if (bias) r.A.block(0, 4, k, 6) = bias->WU.topRows(k) / sigma_m;
    if (s.feature >= 0) {
      // f_o = M (a - g) + K h - (f_r - b_r) - (f_l - b_l), in O.
      Eigen::Vector3d fB = s.fB0;
      if (!s.plate) {
        fB = lin.M * s.agg + s.KK * lin.h - s.fB0;
        if (bias) fB += bias->Rt * (lin.b_r + lin.b_l);
      }
      r.A.block(0, 10, k, 3) = -(s.WR.topRows(k) * skew(fB)) / sigma_m;
    }
    r.c.head(k) = s.Wc.head(k) / sigma_m;
    r.m = k;
  }
  if (s.plate) {
    const int k = r.m;
    r.A.block<3, 1>(k, 0) = -s.agg / sigma_f;
    r.A.block<3, 3>(k, 1) = -s.KK / sigma_f;
    r.A.block<3, 3>(k, 4) = -Eigen::Matrix3d::Identity() / sigma_f;
    r.A.block<3, 3>(k, 7) = -Eigen::Matrix3d::Identity() / sigma_f;
    r.A.block<3, 3>(k, 10).setZero();
    r.c.segment<3>(k) = s.c_f / sigma_f;
    r.f = 3;
  }
  return r;
}

// The common sample, without the generic 6 x 13 layout: three moment rows, no force
// plate, no bias columns; its rows as fixed-size matrices over its parameter columns
// (M, h, then its offset's three when it has a contact feature: NA = 7, else 4), in
// the order of its active list. Same values as rows_of's.
template <int NA>
void fast_rows(const Fit& s, const Linearisation& lin, const Eigen::Matrix3d& J_O, double sigma_m,
               Eigen::Matrix<double, 3, NA>& A, Eigen::Vector3d& c) {
  const Eigen::Vector3d gB = J_O * s.al_B + s.w_B.cross(J_O * s.w_B);
  A.col(0) = (s.WA.col(0) - s.WR * gB) / sigma_m;
  A.template block<3, 3>(0, 1) = s.WA.template block<3, 3>(0, 1) / sigma_m;
  if constexpr (NA == 7) {
    const Eigen::Vector3d fB = lin.M * s.agg + s.KK * lin.h - s.fB0;
    A.template block<3, 3>(0, 4) = -(s.WR * skew(fB)) / sigma_m;
  }
  c = s.Wc / sigma_m;
}

// The IRLS weight of a sample with whitened residual norm x: Huber, or Tukey's biweight.
double robust_weight(double x, const IdentifyOptions& opt, bool tukey) {
  return tukey ? (x < opt.tukey_c ? std::pow(1.0 - (x / opt.tukey_c) * (x / opt.tukey_c), 2) : 0.0)
               : (x <= opt.huber_k ? 1.0 : opt.huber_k / x);
}

// Local column j of a sample's rows -> global column, or -1 (not a parameter).
int global_col(int j, int feature, const Layout& L) {
  if (j < 4) return j;
  if (j < 10) return L.bias >= 0 ? L.bias + (j - 4) : -1;
  return feature >= 0 ? L.feature[static_cast<std::size_t>(feature)] + (j - 10) : -1;
}

// The geometry that follows from the pose: the moment point, an edge's direction, the levers.
void set_geometry(Sample& s) {
  if (s.v_in_O) s.v = s.p_WO + s.R * s.v_O;
  // The moment rows, less the directions an unlogged palm torsion enters (R n_O for each
  // touching palm's face normal n_O, an object axis): what remains holds whatever the
  // torsions are. Built from the object's axes, so that the halves' poses (the instruments)
  // give the same rows, continuously.
  const unsigned tx = s.torsion_axes;
  switch (s.base) {
    case Sample::Rows::Point:
      if (tx == 0) {
        s.rows = 3;
        s.P.setIdentity();
        break;
      }
      s.rows = 0;
      for (int k = 0; k < 3; ++k)
        if (!(tx >> k & 1u)) s.P.row(s.rows++) = s.R.col(k).transpose();
      break;
    case Sample::Rows::Horizontal: {
      s.rows = 2;
      s.P.topRows(2) << 1, 0, 0, 0, 1, 0;
      Eigen::Vector3d d = Eigen::Vector3d::Zero();  // the horizontal direction normal to the torsions
      for (int k = 0; k < 3 && s.rows > 0; ++k) {
        if (!(tx >> k & 1u)) continue;
        const Eigen::Vector3d n(s.R(0, k), s.R(1, k), 0.0);
        if (n.norm() < 1e-6) continue;  // a vertical torsion has no horizontal moment
        const Eigen::Vector3d dk = Eigen::Vector3d::UnitZ().cross(n).normalized();
        if (s.rows == 2) {
          d = dk;
          s.rows = 1;
        } else if (std::abs(d.dot(n.normalized())) > 1e-6) {
          s.rows = 0;  // two torsions with different horizontal parts: nothing horizontal holds
        }
      }
      if (s.rows == 1) s.P.row(0) = d.transpose();
      break;
    }
    case Sample::Rows::None:  // a face without a logged centre of pressure: the force plate's rows only
      s.rows = 0;
      break;
    case Sample::Rows::EdgeLine:
      s.rows = 1;
      for (int k = 0; k < 3; ++k)
        if ((tx >> k & 1u) && std::abs(s.e_O(k)) > 1e-9) s.rows = 0;  // the edge along a palm's normal
      s.P.row(0) = (s.R * s.e_O).transpose();
      break;
  }
  s.u_r = s.p_r - s.v;
  s.u_l = s.p_l - s.v;
  if (s.rigid) {
    const Eigen::Vector3d r0 = s.p_WO - s.v;
    s.a = s.al.cross(r0) + s.w.cross(s.w.cross(r0));
  }
}

// Whitening: hand-force noise of covariance s^2 I gives the moment the covariance s^2 C,
// C = sum_i [u_i]x [u_i]x^T; projected, P C P^T = L L^T, W = L^-1.
void whiten(Sample& s) {
  if (s.rows <= 0) return;
  const Eigen::Matrix3d C = skew(s.u_r) * skew(s.u_r).transpose() + skew(s.u_l) * skew(s.u_l).transpose() +
                            kLeverRegularisation_m2 * Eigen::Matrix3d::Identity();
  const int k = s.rows;
  // Dynamic sizes bounded by 3: the same algorithms as MatrixXd, without the heap.
  const Mat3Max Cp = s.P.topRows(k) * C * s.P.topRows(k).transpose();
  const Mat3Max Lc = Cp.llt().matrixL();
  s.W.topLeftCorner(k, k) = Lc.inverse();
}

// The physically bounded answer: the Mahalanobis-nearest point of (M, c) to the
// unconstrained estimate within M > 0 and the CoM box, by Ceres with bounds.
struct Mahalanobis {
  Eigen::Matrix4d L;  // information^(1/2)
  Eigen::Vector4d x0;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < 4; ++i) {
      T acc(0.0);
      for (int j = 0; j < 4; ++j) acc += T(L(i, j)) * (x[j] - T(x0(j)));
      r[i] = acc;
    }
    return true;
  }
};

}  // namespace

std::string IdentifyOptions::validate() const {
  if (mass_prior && !(mass_prior->sigma_kg > 0.0 && mass_prior->mass_kg > 0.0))
    return "the mass prior needs a positive mass and a positive sigma";
  if (!(huber_k > 0.0) || !(tukey_c > 0.0) || !(outlier_sigma > 0.0) || !(undetermined_share > 0.0) ||
      !(constraint_sigma > 0.0) || !(hampel_k > 0.0) || !(hampel_floor_N >= 0.0))
    return "tolerances must be positive";
  if (hampel_half_window < 1) return "the spike filter needs a half window of at least 1 sample";
  if (!(block_s > 0.0)) return "the sandwich block length must be positive";
  if (!(max_outlier_share > 0.0 && max_outlier_share <= 1.0)) return "the largest share of outliers must be in (0, 1]";
  if (!(outlier_floor_N >= 0.0) || !std::isfinite(outlier_floor_N)) return "the outliers' force floor must be 0 or positive";
  if (!(max_residual_noise_ratio > 0.0)) return "the residuals' largest spread against the sensors' noise must be positive";
  if (!(max_orientation_noise_rad > 0.0) || !(max_orientation_noise_plain_rad > 0.0))
    return "the orientation noise limits must be positive";
  if (!(max_sigma_mass_share >= 0.0) || !(max_sigma_com_horizontal_m >= 0.0) || !(max_sigma_com_vertical_m >= 0.0))
    return "the reporting precision limits must be 0 (off) or positive";
  if (!(contact_offset_sigma_m > 0.0)) return "the contact offset prior must be positive";
  if (!(tare_clearance_m > 0.0)) return "the tare clearance must be positive";
  if (!(contact_check_force_N >= 0.0) || !std::isfinite(contact_check_force_N) || !(contact_check_m > 0.0) || !std::isfinite(contact_check_m))
    return "the contact check needs a force of 0 (off) or more and a positive distance";
  if (!(com_margin_m >= 0.0)) return "the CoM margin must be 0 or positive";
  if (threads < 1) return "threads must be at least 1";
  if (!(max_angular_acceleration_radps2 >= 0.0)) return "the angular acceleration limit must be 0 (off) or positive";
  if (const std::string e = contact.validate(); !e.empty()) return e;
  if (const std::string e = motion.validate(); !e.empty()) return e;
  return {};
}

std::vector<std::string> identify_required_columns() {
  std::vector<std::string> r = models::kObjectPoseColumns;
  r.insert(r.end(), models::kHandPointColumns.begin(), models::kHandPointColumns.end());
  r.insert(r.end(), models::kHandForceColumns.begin(), models::kHandForceColumns.end());
  return r;
}

namespace {

namespace {

// Rows of a log fitted at most (IdentifyOptions has no say: a bound on memory). A longer
// log is fitted on one row in ceil(rows / kMaxFitRows), its motion still estimated from
// every row: a 10-hour 200 Hz log (7.2 M rows) on every 72nd. 100,000 rows hold the fit's
// memory near that of a 72,000-row log (issue 14: flat within 2x; measured 1.2x). The
// reported sigma is that of the rows fitted: honest, and up to sqrt(stride) wider than a
// fit of every row would give where the residuals are white (less where they are
// correlated over rows, as a log's force filters make them).
constexpr std::size_t kMaxFitRows = 100'000;
// Tare candidates kept per hand at most (a stride doubled past it): the median of 131,072
// of a hand's clear samples is within 0.3 % of their noise of the median of all of them.
constexpr std::size_t kMaxTareValues = std::size_t{1} << 17;

}  // namespace

namespace {

// What the fit needs of a log, built segment by segment so that a long log is never held
// whole (issue 14). Two passes over the segments: the first gathers the tare (the median
// offsets of hands clear of the object), the second the usable samples with the tare
// applied. A segment is a trace whose core rows [lo, hi) have around them every row their
// windows reach (the motion fits' +-rate_half_window_s, the contact dwell, the Hampel
// filter's rows), so that a core row's analysis is the whole log's; its first row has an
// even index in the log (the split-sample instruments fit the rows of each parity).
class FrontEnd {
 public:
  struct Analysis {
    analysis::ObjectMotion motion, split[2];
    analysis::ContactSeries contact;
    std::vector<bool> spike;
  };

  FrontEnd(const models::Scenario& sc, const IdentifyOptions& opt, const std::vector<std::string>& names, std::string source)
      : sc_(sc), opt_(opt), box_(sc.object), g_(0, 0, -opt.gravity_mps2) {
    models::Trace head;
    head.source = std::move(source);
    head.names = names;
    out.dynamics = opt.dynamics;
    out.floor_force_logged = models::has_column_group(head, models::kFloorForceColumns, "floor force");
    out.hand_couples_logged =
        models::has_column_group(head, models::trace_schema::kHandCouples.columns, models::trace_schema::kHandCouples.name);
    out.contact_point_logged =
        models::has_column_group(head, models::trace_schema::kContactPoint.columns, models::trace_schema::kContactPoint.name);
    out.instruments = false;  // decided with the tare, from the log's orientation noise (finish_tare)
  }

  /// The rows' context a segment needs on each side of its core: time and rows.
  double context_s() const {
    return std::max(opt_.motion.rate_half_window_s, opt_.motion.half_window_s) + opt_.contact.min_dwell_s + 0.1;
  }
  std::size_t context_rows() const { return static_cast<std::size_t>(opt_.hampel_half_window) + 2; }

  /// The log's length, known after the first pass: the fitted rows' stride.
  void set_rows(std::size_t rows) {
    out.samples_total = rows;
    stride_ = std::max<std::size_t>(1, (rows + kMaxFitRows - 1) / kMaxFitRows);
  }
  std::size_t stride() const { return stride_; }

  /// `samples`: what the sample pass needs (the instruments' half-rate motion and the
  /// contact series) besides what the tare needs (the motion and the spikes).
  Analysis analyse(const models::Trace& seg, bool samples = true) const {
    Analysis a;
    const std::size_t n = seg.rows();
    const auto& t = seg.column("t");
    a.motion = analysis::object_motion(seg, opt_.motion);
    if (samples) {
      if (out.instruments) add_halves(seg, a);
      a.contact = analysis::classify_contact_series(box_, t, a.motion.R_WO, a.motion.p_WO, opt_.contact);
    }
    // Wrist-force spikes: a Hampel filter on every hand-force channel (and the plate). The
    // window [i - hw, i + hw] of plausible values, kept sorted as it slides: its median and
    // MAD are the same order statistics a selection over a copy gives.
    const int n_force = out.floor_force_logged ? 9 : 6;
    a.spike.assign(n, false);
    const std::size_t hw = static_cast<std::size_t>(opt_.hampel_half_window);
    const auto plausible = [](double v) { return std::abs(v) <= kMaxPlausibleForce_N; };
    detail::SlidingMedian win(2 * hw + 1);
    for (int c = 0; c < n_force; ++c) {
      const double* x = seg.column(force_name(c)).data();
      win.clear();
      for (std::size_t j = 0; j < std::min(n, hw + 1); ++j)
        if (plausible(x[j])) win.insert(x[j]);
      for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) {
          if (i + hw < n && plausible(x[i + hw])) win.insert(x[i + hw]);
          if (i >= hw + 1 && plausible(x[i - hw - 1])) win.erase(x[i - hw - 1]);
        }
        if (!plausible(x[i])) {
          a.spike[i] = true;
          continue;
        }
        const double med = win.median();
        const double sd = 1.4826 * win.median_abs_deviation(med);
        if (std::abs(x[i] - med) > opt_.hampel_k * sd + opt_.hampel_floor_N) a.spike[i] = true;
      }
    }
    return a;
  }

  /// Errors in variables: the pose from the even and from the odd rows (independent noise).
  void add_halves(const models::Trace& seg, Analysis& a) const {
    for (int h = 0; h < 2; ++h) a.split[h] = analysis::object_motion_half(seg, h, opt_.motion);
  }

  // ---- pass 1, the tare: the sensor offset of a hand clear of the object ----
  void tare_segment(const models::Trace& seg, const Analysis& a, std::size_t lo, std::size_t hi) {
    check_contact_points(seg, a, lo, hi);
    tare_noise_sum_ += a.motion.orientation_noise_rad * static_cast<double>(hi - lo);
    tare_noise_rows_ += hi - lo;
    if (!opt_.tare) return;
    const Hands hands(seg);
    const analysis::TareOptions to = tare_options();
    for (std::size_t i = lo; i < hi; ++i) {
      if (a.spike[i]) continue;
      for (int h = 0; h < 2; ++h)
        tare_[static_cast<std::size_t>(h)].add(seg.first_row + i, outside_m(a, hands.point(h, i), i), hands.force(h, i), to);
    }
  }

  void finish_tare() {
    // Errors in variables, as the log's noise calls for them: the split-sample instruments
    // remove the bias the orientation's noise gives plain least squares, at the price of a
    // wider sigma (the half-rate fits are noisier); below max_orientation_noise_plain_rad
    // that bias is under a quarter of sigma (it grows with the noise's square: 2 sigma at
    // 0.87 mrad on the family), and the plain fit's precision is kept.
    const double noise = tare_noise_rows_ ? tare_noise_sum_ / static_cast<double>(tare_noise_rows_) : 0.0;
    out.instruments = opt_.errors_in_variables && noise > opt_.max_orientation_noise_plain_rad;
    out.tare_right = tare_[0].result(tare_options());
    out.tare_left = tare_[1].result(tare_options());
  }

  // ---- pass 2: which samples the equations hold for ----
  void sample_segment(const models::Trace& seg, const Analysis& an, std::size_t lo, std::size_t hi) {
    const analysis::ObjectMotion& motion = an.motion;
    const analysis::ObjectMotion* split = an.split;
    const auto col = [&](std::string_view c) { return seg.column(c).data(); };
    const Hands hands(seg);
    const auto& t = seg.column("t");
    const double* fo[3] = {nullptr, nullptr, nullptr};
    if (out.floor_force_logged)
      for (int k = 0; k < 3; ++k) fo[k] = col(force_name(6 + k));
    const double* tq[6] = {};
    if (out.hand_couples_logged) {
      for (int k = 0; k < 6; ++k) tq[k] = col(models::trace_schema::kHandCouples.columns[static_cast<std::size_t>(k)]);
    }
    const auto& contact = models::trace_schema::kContactPoint.columns;
    const double *cpx = out.contact_point_logged ? col(contact[0]) : nullptr,
                 *cpy = out.contact_point_logged ? col(contact[1]) : nullptr,
                 *cpz = out.contact_point_logged ? col(contact[2]) : nullptr;
    noise_sum_ += motion.orientation_noise_rad * static_cast<double>(hi - lo);
    noise_rows_ += hi - lo;
    for (std::size_t i = lo; i < hi; ++i) {
      if ((seg.first_row + i) % stride_ != 0) continue;
      // The row's place among the fitted rows.
      const std::size_t k_row = out.t_s.size();
      out.t_s.push_back(t[i]);
      out.contact.push_back(static_cast<int>(ContactMode::Airborne));
      out.used.push_back(false);
      out.outlier.push_back(false);
      out.residual.push_back(kNaN);
      out.residual_closed_form.push_back(kNaN);
      const analysis::ContactState& cs = an.contact.state[i];
      out.contact[k_row] = static_cast<int>(cs.mode);
      if (cs.mode == ContactMode::Penetrating) {
        ++out.excluded_penetrating;
        continue;
      }
      if (!motion.valid[i] || (out.instruments && !(split[0].valid[i] && split[1].valid[i]))) {
        ++out.excluded_motion;
        continue;
      }
      if (!an.contact.stable[i]) {
        ++out.excluded_transition;
        continue;
      }
      if (an.spike[i]) {
        ++out.excluded_spikes;
        continue;
      }
      if (opt_.max_angular_acceleration_radps2 > 0.0 && motion.alpha_W[i].norm() > opt_.max_angular_acceleration_radps2) {
        ++out.excluded_dynamic;
        continue;
      }
      Sample s;
      s.index = k_row;
      s.t = t[i];
      s.R = motion.R_WO[i];
      s.p_WO = motion.p_WO[i];
      s.w = motion.w_W[i];
      s.al = motion.alpha_W[i];
      s.a = motion.a_WO[i];
      s.plate = out.floor_force_logged;
      if (s.plate) s.f_o = {fo[0][i], fo[1][i], fo[2][i]};
      // The moment point and the rows that hold about it.
      const auto vertex_O = [&](int k) { return models::vertex_position_O(box_, static_cast<Vertex>(k)); };
      bool moments = true;
      if (out.contact_point_logged && cs.mode != ContactMode::Airborne) {
        // About the logged centre of pressure: a point contact transmits no moment; on an
        // edge or a face the friction's moment about it is vertical only.
        s.v = {cpx[i], cpy[i], cpz[i]};
        s.base = cs.mode == ContactMode::Vertex ? Sample::Rows::Point : Sample::Rows::Horizontal;
      } else if (cs.mode == ContactMode::Vertex) {
        s.v_in_O = true;
        s.v_O = vertex_O(cs.vertex);
        s.feature = cs.vertex;
      } else if (cs.mode == ContactMode::Edge) {
        s.v_in_O = true;
        s.v_O = vertex_O(cs.edge[0]);
        s.e_O = (vertex_O(cs.edge[1]) - s.v_O).normalized();
        s.base = Sample::Rows::EdgeLine;
        s.feature = edge_feature(cs.edge);
      } else if (cs.mode == ContactMode::Airborne) {
        // No floor force: the balance holds about any point; the lowest vertex.
        int low = 0;
        for (int k = 1; k < 4; ++k)
          if (cs.height_m[static_cast<std::size_t>(k)] < cs.height_m[static_cast<std::size_t>(low)]) low = k;
        s.v_in_O = true;
        s.v_O = vertex_O(low);
      } else {
        moments = false;  // a face without a logged centre of pressure
        s.base = Sample::Rows::None;
      }
      if (!moments && !s.plate) {
        (cs.mode == ContactMode::Face ? out.excluded_face : out.excluded_airborne)++;
        continue;
      }
      if (s.feature >= 0 && out.contact_point_logged) s.feature = -1;
      // On the floor the contact does not move (slip is judged elsewhere): the origin's
      // acceleration follows from the rotation about it, free of the position's noise (its
      // second derivative is the noisiest regressor of a hardware log).
      s.rigid = moments && cs.mode != ContactMode::Airborne;
      s.p_r = hands.point(0, i);
      s.p_l = hands.point(1, i);
      // Unlogged palm couples: a palm pressed on a face transmits, besides its force at its
      // centre of pressure, a torsion about the face's normal (its friction's moment, up to
      // mu f_n times the palm's radius: 2.6 N m measured on the family's 8 kg box, 0.016 m
      // per newton of grip). Unlogged, it is left out: the moment rows about that normal go.
      if (!out.hand_couples_logged && moments)
        for (int h = 0; h < 2; ++h) {
          const Eigen::Vector3d p_h = h == 0 ? s.p_r : s.p_l;
          if (outside_m(an, p_h, i) > opt_.tare_clearance_m) continue;  // not touching (the tare's test)
          int k = 0;
          box_excess_m(an, p_h, i).maxCoeff(&k);
          s.torsion_axes |= 1u << k;
        }
      set_geometry(s);
      s.f_r = hands.force(0, i) - out.tare_right.offset_N;
      s.f_l = hands.force(1, i) - out.tare_left.offset_N;
      // What the rows left out would have brought, were the couples logged: the moment rows
      // of the sample in full, for the prediction the warning gives (information of (M, h)).
      Eigen::Matrix4d info_full = Eigen::Matrix4d::Zero();
      if (s.torsion_axes != 0) {
        Sample sf = s;
        sf.torsion_axes = 0;
        set_geometry(sf);
        whiten(sf);
        const Fit ff = fit_of(sf, g_, opt_.dynamics, nullptr);
        info_full = ff.WA.topRows(sf.rows).transpose() * ff.WA.topRows(sf.rows);
        if (sf.rows > s.rows) ++out.couples.samples_left_out;
      }
      if (moments && s.rows == 0 && !s.plate) {
        ++out.excluded_unlogged_couples;
        out.couples.info_full += info_full;
        continue;
      }
      if (cs.mode == ContactMode::Vertex) {
        s.vertex = cs.vertex;
        ++vertex_samples[cs.vertex];
      }
      if (out.hand_couples_logged) s.tau = Eigen::Vector3d(tq[0][i] + tq[3][i], tq[1][i] + tq[4][i], tq[2][i] + tq[5][i]);
      whiten(s);
      switch (cs.mode) {
        case ContactMode::Vertex: ++out.samples_vertex; break;
        case ContactMode::Edge: ++out.samples_edge; break;
        case ContactMode::Face: ++out.samples_face; break;
        default: ++out.samples_airborne; break;
      }
      if (s.feature >= 0) ++feature_samples[static_cast<std::size_t>(s.feature)];
      out.used[k_row] = true;
      BiasCols* bc = nullptr;
      if (opt_.estimate_hand_bias) bc = &bias_cols.emplace_back();
      samples.push_back(fit_of(s, g_, opt_.dynamics, bc));
      {
        // This log's information of (M, h) at unit noise, and what a force plate would add.
        const Fit& f = samples.back();
        const Eigen::Matrix4d info = f.WA.topRows(f.rows).transpose() * f.WA.topRows(f.rows);
        info_log += info;
        if (!out.hand_couples_logged) {
          out.couples.info_kept += info;
          out.couples.info_full += s.torsion_axes != 0 ? info_full : info;
        }
        if (!s.plate) {
          Eigen::Matrix<double, 3, 4> Af;
          Af << f.agg, f.KK;
          info_plate += Af.transpose() * Af;
        }
      }
      if (out.instruments) {
        // The same sample with the pose of each half: its regressors carry independent noise.
        for (int h = 0; h < 2; ++h) {
          Sample sh = s;
          sh.R = split[h].R_WO[i];
          sh.p_WO = split[h].p_WO[i];
          sh.w = split[h].w_W[i];
          sh.al = split[h].alpha_W[i];
          sh.a = split[h].a_WO[i];
          set_geometry(sh);
          // The instruments pair each of the sample's rows with the same row of the halves:
          // where a half's pose would count the rows differently (a torsion's horizontal part
          // near zero), it takes the sample's.
          if (sh.rows != s.rows) {
            sh.rows = s.rows;
            sh.P = s.P;
          }
          BiasCols* hb = opt_.estimate_hand_bias ? &half_bias[h].emplace_back() : nullptr;
          halves[h].push_back(fit_of(sh, g_, opt_.dynamics, hb));
        }
      }
    }
  }

  /// The logged orientation's noise: the segments' medians, weighted by their core rows.
  double orientation_noise_rad() const { return noise_rows_ ? noise_sum_ / static_cast<double>(noise_rows_) : 0.0; }

  IdentifySummary out;
  std::vector<Fit> samples;
  std::vector<BiasCols> bias_cols;  // per sample, only when the biases are estimated
  // Errors in variables: each usable sample's fixed rows again from each half's pose.
  std::vector<Fit> halves[2];
  std::vector<BiasCols> half_bias[2];
  std::map<int, std::size_t> vertex_samples;
  std::array<std::size_t, kFeatures> feature_samples{};
  Eigen::Matrix4d info_log = Eigen::Matrix4d::Zero(), info_plate = Eigen::Matrix4d::Zero();  // of (M, h), unit noise
  double select_s = 0.0;

 private:
  // The hands' and the floor's force columns (the trace schema's), in that order.
  static const std::string& force_name(int k) {
    return k < 6 ? models::kHandForceColumns[static_cast<std::size_t>(k)] : models::kFloorForceColumns[static_cast<std::size_t>(k - 6)];
  }
  // The hands' logged points and forces, resolved once per segment.
  struct Hands {
    explicit Hands(const models::Trace& seg) {
      for (std::size_t k = 0; k < 6; ++k) c[k] = seg.column(models::kHandPointColumns[k]).data();
      for (std::size_t k = 0; k < 6; ++k) c[6 + k] = seg.column(models::kHandForceColumns[k]).data();
    }
    Eigen::Vector3d point(int h, std::size_t i) const { return {c[3 * h][i], c[3 * h + 1][i], c[3 * h + 2][i]}; }
    Eigen::Vector3d force(int h, std::size_t i) const { return {c[6 + 3 * h][i], c[7 + 3 * h][i], c[8 + 3 * h][i]}; }
    const double* c[12];
  };
  // The log against the scenario's box (IdentifyOptions::contact_check_force_N): a hand that
  // pushes must touch the box where the log says it does.
  void check_contact_points(const models::Trace& seg, const Analysis& a, std::size_t lo, std::size_t hi) const {
    if (!(opt_.contact_check_force_N > 0.0)) return;
    const Hands hands(seg);
    for (std::size_t i = lo; i < hi; ++i) {
      if (a.spike[i]) continue;
      for (int h = 0; h < 2; ++h) {
        const double f = hands.force(h, i).norm();
        if (!(f >= opt_.contact_check_force_N)) continue;
        const double off = surface_distance_m(a, hands.point(h, i), i);
        if (off <= opt_.contact_check_m) continue;
        const std::string who = h == 0 ? "right" : "left";
        throw InputError(seg.source, seg.line_of_row(i), seg.find(models::kHandPointColumns[static_cast<std::size_t>(3 * h)]) + 1,
                         "the " + who + " hand pushes " + fmt(f) + " N at a point " + fmt(off) +
                             " m from the surface of the scenario's box (" + fmt(box_.size_m.x()) + " x " + fmt(box_.size_m.y()) +
                             " x " + fmt(box_.size_m.z()) + " m at the logged pose): expected its contact point within " +
                             fmt(opt_.contact_check_m) + " m of it (is object.size_m the logged object's?)");
      }
    }
  }
  // A world point against the object's box at sample i, per object axis (analysis/tare.h).
  Eigen::Vector3d box_excess_m(const Analysis& a, const Eigen::Vector3d& p_W, std::size_t i) const {
    return analysis::box_excess_m(box_, a.motion.R_WO[i], a.motion.p_WO[i], p_W);
  }
  // Distance of a world point from the object box's surface, inside or out.
  double surface_distance_m(const Analysis& a, const Eigen::Vector3d& p_W, std::size_t i) const {
    const Eigen::Vector3d d = box_excess_m(a, p_W, i);
    return d.maxCoeff() > 0.0 ? d.cwiseMax(0.0).norm() : -d.maxCoeff();
  }
  // Distance of a world point outside the object's box (0 inside): the tare's test.
  double outside_m(const Analysis& a, const Eigen::Vector3d& p_W, std::size_t i) const {
    return analysis::outside_box_m(box_, a.motion.R_WO[i], a.motion.p_WO[i], p_W);
  }
  analysis::TareOptions tare_options() const {
    analysis::TareOptions t;
    t.enabled = opt_.tare;
    t.clearance_m = opt_.tare_clearance_m;
    t.min_samples = opt_.tare_min_samples;
    return t;
  }
  const models::Scenario& sc_;
  const IdentifyOptions& opt_;
  const models::BoxObject& box_;
  const Eigen::Vector3d g_;
  std::size_t stride_ = 1;
  std::array<analysis::HandTare, 2> tare_{analysis::HandTare(kMaxTareValues), analysis::HandTare(kMaxTareValues)};
  double noise_sum_ = 0.0, tare_noise_sum_ = 0.0;
  std::size_t noise_rows_ = 0, tare_noise_rows_ = 0;
};

IdentifySummary identify_core(FrontEnd& fe, const models::Scenario& sc, const IdentifyOptions& opt,
                              Eigen::Matrix4d& corr_x) {
  corr_x.setIdentity();
  init_logging();
  using Clock = std::chrono::steady_clock;
  auto mark = Clock::now();
  const auto lap = [&mark] {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - mark).count();
    mark = now;
    return s;
  };
  IdentifySummary out = std::move(fe.out);
  const models::BoxObject& box = sc.object;
  const Eigen::Vector3d g(0, 0, -opt.gravity_mps2);
  const double M_ref = box.mass_kg;
  const double L_ref = box.size_m.maxCoeff();
  const std::size_t n = out.samples_total;  // the log's rows (the fitted rows: out.used)
  std::vector<Fit>& samples = fe.samples;
  std::vector<BiasCols>& bias_cols = fe.bias_cols;
  std::vector<Fit>(&halves)[2] = fe.halves;
  std::vector<BiasCols>(&half_bias)[2] = fe.half_bias;
  std::map<int, std::size_t>& vertex_samples = fe.vertex_samples;
  std::array<std::size_t, kFeatures>& feature_samples = fe.feature_samples;
  out.samples_used = samples.size();
  out.fit_stride = fe.stride();
  lap();
  out.timing.select_s = fe.select_s;

  // ---- parameters ----
  Layout L;
  if (opt.estimate_hand_bias) {
    L.bias = L.p;
    L.p += 6;
  }
  L.feature.fill(-1);
  for (int f = 0; f < kFeatures; ++f)
    if (feature_samples[static_cast<std::size_t>(f)] > 0) {
      L.feature[static_cast<std::size_t>(f)] = L.p;
      L.p += 3;
    }
  const int p = L.p;
  // Physical scale of each parameter: the identifiability threshold and the conditioning.
  Eigen::VectorXd scale(p);
  scale(0) = M_ref;
  scale.segment<3>(1).setConstant(M_ref * L_ref);
  if (L.bias >= 0) scale.segment<6>(L.bias).setConstant(1.0);
  for (int f = 0; f < kFeatures; ++f)
    if (L.feature[static_cast<std::size_t>(f)] >= 0) scale.segment<3>(L.feature[static_cast<std::size_t>(f)]).setConstant(0.01);
  // Priors: the weak ones, the user's mass prior, the offsets' prior. theta ~ N(mu, diag(1/prec)).
  Eigen::VectorXd prior_mu = Eigen::VectorXd::Zero(p), prior_prec = Eigen::VectorXd::Zero(p);
  prior_mu(0) = M_ref;
  prior_prec(0) = 1.0 / std::pow(kWeakMassPriorShare * M_ref, 2);
  prior_mu.segment<3>(1) = M_ref * box.p_OOcm_O;
  prior_prec.segment<3>(1).setConstant(1.0 / std::pow(kWeakComPriorSizes * M_ref * L_ref, 2));
  if (opt.mass_prior) {
    const double pm = 1.0 / std::pow(opt.mass_prior->sigma_kg, 2);
    prior_mu(0) = (prior_mu(0) * prior_prec(0) + opt.mass_prior->mass_kg * pm) / (prior_prec(0) + pm);
    prior_prec(0) += pm;
  }
  if (L.bias >= 0) prior_prec.segment<6>(L.bias).setConstant(1.0 / std::pow(kWeakBiasPrior_N, 2));
  for (int f = 0; f < kFeatures; ++f)
    if (L.feature[static_cast<std::size_t>(f)] >= 0)
      prior_prec.segment<3>(L.feature[static_cast<std::size_t>(f)]).setConstant(1.0 / std::pow(opt.contact_offset_sigma_m, 2));

  Linearisation lin;
  lin.M = M_ref;
  lin.h = M_ref * box.p_OOcm_O;
  {
    const Eigen::Vector3d s2 = box.size_m.cwiseProduct(box.size_m);
    lin.J_unit_c = Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal();
    lin.J_unit_c /= 12.0;
  }
  double sigma_m = 1.0, sigma_f = 1.0;
  // The priors enter in the scaled units of the rows: with rows divided by the noise
  // scales, a prior precision is in 1 / (parameter unit)^2 directly.
  Eigen::MatrixXd H(p, p);
  Eigen::VectorXd theta = prior_mu;
  // A sample's rows into the normal equations: only the local columns that are
  // parameters (4 of 13 without biases or an offset), the lower triangle mirrored.
  struct Active {
    int na = 0;
    int local[13], global[13];
  };
  // The active columns depend on the sample's contact feature only: one list per feature.
  std::array<Active, kFeatures + 1> actives;
  for (int f = -1; f < kFeatures; ++f) {
    Active& a = actives[static_cast<std::size_t>(f + 1)];
    for (int j = 0; j < 13; ++j) {
      const int c = global_col(j, f, L);
      if (c >= 0) {
        a.local[a.na] = j;
        a.global[a.na++] = c;
      }
    }
  }
  const auto active_of = [&](const Fit& s) -> const Active& { return actives[static_cast<std::size_t>(s.feature + 1)]; };
  const auto add_rows = [](const Rows& r, int k, const Active& ac, double wgt, Eigen::MatrixXd& Hm,
                           Eigen::VectorXd& bv) {
    const double* A = r.A.data();  // column-major, 6 rows
    const double* c = r.c.data();
    for (int a = 0; a < ac.na; ++a) {
      const double* ca = A + 6 * ac.local[a];
      double sc = 0.0;
      for (int i = 0; i < k; ++i) sc += ca[i] * c[i];
      bv(ac.global[a]) -= wgt * sc;
      for (int b = 0; b <= a; ++b) {
        const double* cb = A + 6 * ac.local[b];
        double sab = 0.0;
        for (int i = 0; i < k; ++i) sab += ca[i] * cb[i];
        const double v = wgt * sab;
        Hm(ac.global[a], ac.global[b]) += v;
        if (b != a) Hm(ac.global[b], ac.global[a]) += v;
      }
    }
  };
  // The whitened residual r = A theta + c of a sample, over its parameter columns.
  const auto residual_of = [](const Rows& r, int k, const Active& ac, const Eigen::VectorXd& th) {
    Vec6Max res = r.c.head(k);
    for (int a = 0; a < ac.na; ++a) {
      const double x = th(ac.global[a]);
      const double* ca = r.A.data() + 6 * ac.local[a];
      for (int i = 0; i < k; ++i) res(i) += ca[i] * x;
    }
    return res;
  };
  // Per contact feature, the fast samples' normal equations in their compact columns,
  // added into the global ones once per pass.
  std::array<Eigen::Matrix<double, 7, 7>, kFeatures + 1> Hc;
  std::array<Eigen::Matrix<double, 7, 1>, kFeatures + 1> bc;
  const auto fast = [&](const Fit& s) { return s.rows == 3 && !s.plate && bias_cols.empty(); };
  const auto clear_compact = [&] {
    for (auto& m : Hc) m.setZero();
    for (auto& v : bc) v.setZero();
  };
  const auto add_compact = [&](Eigen::MatrixXd& Hm, Eigen::VectorXd& bv) {
    for (std::size_t f = 0; f < Hc.size(); ++f) {
      const Active& ac = actives[f];
      const int na = std::min(ac.na, 7);
      for (int a = 0; a < na; ++a) {
        bv(ac.global[a]) += bc[f](a);
        for (int b = 0; b < na; ++b) Hm(ac.global[a], ac.global[b]) += Hc[f](a, b);
      }
    }
  };
  // A fast sample at th: its compact rows, residual, and (weight w != 0) its normal equations.
  const auto fast_sample = [&](const Fit& s, const Eigen::Matrix3d& J_O, const Eigen::VectorXd& th, double* u,
                               Eigen::Vector3d* res_out, double (*weigh)(double, const IdentifyOptions&, bool),
                               bool tukey, double* w_out, bool add) {
    const std::size_t f = static_cast<std::size_t>(s.feature + 1);
    const Active& ac = actives[f];
    const auto run = [&](auto na_tag) {
      constexpr int NA = decltype(na_tag)::value;
      Eigen::Matrix<double, 3, NA> A;
      Eigen::Vector3d c;
      fast_rows<NA>(s, lin, J_O, sigma_m, A, c);
      double w = w_out ? *w_out : 1.0;
      if (u || res_out || weigh) {
        Eigen::Matrix<double, NA, 1> x;
        for (int a = 0; a < NA; ++a) x(a) = th(ac.global[a]);
        const Eigen::Vector3d res = A * x + c;
        const double un = std::sqrt(res.squaredNorm() / 3.0);
        if (u) *u = un;
        if (res_out) *res_out = res;
        if (weigh) w = *w_out = weigh(un, opt, tukey);
      }
      if (add && w != 0.0) {
        Hc[f].template topLeftCorner<NA, NA>().noalias() += w * (A.transpose() * A);
        bc[f].template head<NA>().noalias() -= w * (A.transpose() * c);
      }
    };
    if (ac.na == 7) run(std::integral_constant<int, 7>{});
    else run(std::integral_constant<int, 4>{});
  };
  // Errors in variables: sample q's normal equations from its two halves' rows,
  // (A_b^T A_a + A_a^T A_b) / 2 and (A_b^T c_a + A_a^T c_b) / 2 (symmetric; E = A^T A).
  const auto half_rows = [&](int h, std::size_t q, const Eigen::Matrix3d& J_O) {
    return rows_of(halves[h][q], half_bias[h].empty() ? nullptr : &half_bias[h][q], lin, J_O, sigma_m, sigma_f);
  };
  const auto add_instrumented_rows = [](const Rows& ra, const Rows& rb, const Active& ac, double wgt,
                                        Eigen::MatrixXd& Hm, Eigen::VectorXd& bv) {
    const int k = ra.m + ra.f;
    const double* A = ra.A.data();  // column-major, 6 rows
    const double* B = rb.A.data();
    const double* ca = ra.c.data();
    const double* cb = rb.c.data();
    for (int a = 0; a < ac.na; ++a) {
      const double* Aa = A + 6 * ac.local[a];
      const double* Ba = B + 6 * ac.local[a];
      double sc = 0.0;
      for (int i = 0; i < k; ++i) sc += Ba[i] * ca[i] + Aa[i] * cb[i];
      bv(ac.global[a]) -= wgt * 0.5 * sc;
      for (int b = 0; b <= a; ++b) {
        const double* Ab = A + 6 * ac.local[b];
        const double* Bb = B + 6 * ac.local[b];
        double sab = 0.0;
        for (int i = 0; i < k; ++i) sab += Ba[i] * Ab[i] + Aa[i] * Bb[i];
        const double v = wgt * 0.5 * sab;
        Hm(ac.global[a], ac.global[b]) += v;
        if (b != a) Hm(ac.global[b], ac.global[a]) += v;
      }
    }
  };
  const auto add_instrumented = [&](std::size_t q, const Eigen::Matrix3d& J_O, double wgt, Eigen::MatrixXd& Hm,
                                    Eigen::VectorXd& bv) {
    add_instrumented_rows(half_rows(0, q, J_O), half_rows(1, q, J_O), active_of(samples[q]), wgt, Hm, bv);
  };
  const auto accumulate = [&](Eigen::MatrixXd& Hm, Eigen::VectorXd& bv, bool weighted) {
    Hm.setZero();
    bv.setZero();
    clear_compact();
    const Eigen::Matrix3d J_O = inertia_O(lin);
    for (std::size_t q = 0; q < samples.size(); ++q) {
      const Fit& s = samples[q];
      double wgt = weighted ? s.weight : 1.0;
      if (wgt == 0.0) continue;
      if (out.instruments) {
        add_instrumented(q, J_O, wgt, Hm, bv);
        continue;
      }
      if (fast(s)) {
        fast_sample(s, J_O, theta, nullptr, nullptr, nullptr, false, &wgt, true);
        continue;
      }
      const Rows r = rows_of(s, bias_cols.empty() ? nullptr : &bias_cols[q], lin, J_O, sigma_m, sigma_f);
      add_rows(r, r.m + r.f, active_of(s), wgt, Hm, bv);
    }
    add_compact(Hm, bv);
  };
  // One robust pass: each sample's weight from its residual at th, and the weighted
  // normal equations from the same rows (one evaluation of the rows, not two).
  const auto reweigh_accumulate = [&](const Eigen::VectorXd& th, bool tukey, Eigen::MatrixXd& Hm,
                                      Eigen::VectorXd& bv) {
    Hm.setZero();
    bv.setZero();
    clear_compact();
    const Eigen::Matrix3d J_O = inertia_O(lin);
    for (std::size_t q = 0; q < samples.size(); ++q) {
      Fit& s = samples[q];
      if (fast(s)) {
        // With the instruments the weight is the full pose's, the equations the halves'.
        fast_sample(s, J_O, th, nullptr, nullptr, &robust_weight, tukey, &s.weight, !out.instruments);
        if (out.instruments && s.weight != 0.0) add_instrumented(q, J_O, s.weight, Hm, bv);
        continue;
      }
      const Rows r = rows_of(s, bias_cols.empty() ? nullptr : &bias_cols[q], lin, J_O, sigma_m, sigma_f);
      const int k = r.m + r.f;
      const Active& ac = active_of(s);
      const Vec6Max res = residual_of(r, k, ac, th);
      s.weight = robust_weight(std::sqrt(res.squaredNorm() / std::max(1, k)), opt, tukey);
      if (s.weight == 0.0) continue;
      if (out.instruments) add_instrumented(q, J_O, s.weight, Hm, bv);
      else add_rows(r, k, ac, s.weight, Hm, bv);
    }
    add_compact(Hm, bv);
  };
  const auto solve = [&](const Eigen::MatrixXd& Hd, const Eigen::VectorXd& bd) {
    const Eigen::MatrixXd Hp = Hd + Eigen::MatrixXd(prior_prec.asDiagonal());
    const Eigen::VectorXd bp = bd + prior_prec.cwiseProduct(prior_mu);
    const Eigen::MatrixXd Hs = scale.asDiagonal() * Hp * scale.asDiagonal();
    const Eigen::VectorXd xs = Hs.ldlt().solve(scale.cwiseProduct(bp));
    return Eigen::VectorXd(scale.cwiseProduct(xs));
  };
  // Per-sample whitened residual vectors at theta.
  const auto residuals = [&](const Eigen::VectorXd& th, std::vector<double>& mom, std::vector<double>& frc,
                             std::vector<double>* norms, std::vector<double>* per_sample) {
    mom.clear();
    frc.clear();
    const Eigen::Matrix3d J_O = inertia_O(lin);
    for (std::size_t q = 0; q < samples.size(); ++q) {
      const Fit& s = samples[q];
      if (fast(s)) {
        double u = 0.0;
        Eigen::Vector3d res;
        fast_sample(s, J_O, th, &u, &res, nullptr, false, nullptr, false);
        for (int j = 0; j < 3; ++j) mom.push_back(res(j) * sigma_m);
        if (norms) (*norms)[s.index] = u;
        if (per_sample) (*per_sample)[q] = u;
        continue;
      }
      const Rows r = rows_of(s, bias_cols.empty() ? nullptr : &bias_cols[q], lin, J_O, sigma_m, sigma_f);
      const int k = r.m + r.f;
      const Vec6Max res = residual_of(r, k, active_of(s), th);
      for (int j = 0; j < r.m; ++j) mom.push_back(res(j) * sigma_m);
      for (int j = 0; j < r.f; ++j) frc.push_back(res(r.m + j) * sigma_f);
      const double u = std::sqrt(res.squaredNorm() / std::max(1, k));
      if (norms) (*norms)[s.index] = u;
      if (per_sample) (*per_sample)[q] = u;
    }
  };
  const auto update_lin = [&](const Eigen::VectorXd& th) {
    // The fixed point's mass stays physical while the data have not determined it.
    lin.M = th(0) > 0.05 * M_ref ? th(0) : M_ref;
    lin.h = th.segment<3>(1);
    if (L.bias >= 0) {
      lin.b_r = th.segment<3>(L.bias);
      lin.b_l = th.segment<3>(L.bias + 3);
    }
  };

  if (samples.size() < opt.min_samples) {
    const std::string why = "only " + std::to_string(samples.size()) + " of " + std::to_string(n) +
                            " samples are usable (expected at least " + std::to_string(opt.min_samples) +
                            "; face contact without a logged contact point or force plate: " +
                            std::to_string(out.excluded_face) + ", below the floor: " +
                            std::to_string(out.excluded_penetrating) + ", contact changing: " +
                            std::to_string(out.excluded_transition) + ", spikes: " + std::to_string(out.excluded_spikes) +
                            (opt.max_angular_acceleration_radps2 > 0.0
                                 ? ", accelerating: " + std::to_string(out.excluded_dynamic)
                                 : std::string()) +
                            ")";
    out.robust.mass.reason = out.robust.com.reason = why;
    out.closed_form = out.robust;
    out.checks.push_back(make_check("identify: enough usable samples", static_cast<double>(samples.size()),
                                    Check::Relation::AtLeast, static_cast<double>(opt.min_samples), "samples", why));
    out.solver_message = why;
    return out;
  }

  // ---- closed form: weighted least squares on the cleaned samples, passes for the scales and the linearisation ----
  Eigen::VectorXd bvec(p);
  std::vector<double> mom, frc;
  // Each pass re-linearises (the inertia about the origin, the offsets' floor force, the
  // noise scales): a fixed-point iteration. On a tall heavy box its map can flip the
  // estimate between two states about the answer (box_12 of the family: M 8.6 <-> 11.0 kg
  // about 10); where a step reverses the one before, half of it is taken.
  Eigen::VectorXd last_step;
  const auto damped = [&](const Eigen::VectorXd& next) {
    Eigen::VectorXd step = next - theta;
    const Eigen::Vector4d sc = step.head<4>().cwiseQuotient(scale.head<4>());
    if (last_step.size() == 4 && sc.dot(last_step) < -kReversal * sc.norm() * last_step.norm()) step *= 0.5;
    last_step = step.head<4>().cwiseQuotient(scale.head<4>());
    return Eigen::VectorXd(theta + step);
  };
  for (int pass = 0; pass < kMaxClosedFormPasses; ++pass) {
    accumulate(H, bvec, false);
    const Eigen::VectorXd next = damped(solve(H, bvec));
    const double change = ((next - theta).head<4>().cwiseQuotient(scale.head<4>())).cwiseAbs().maxCoeff();
    theta = next;
    update_lin(theta);
    residuals(theta, mom, frc, nullptr, nullptr);
    sigma_m = std::max(mad_sigma(mom), kMinNoise_N);
    sigma_f = frc.empty() ? 1.0 : std::max(mad_sigma(frc), kMinNoise_N);
    if (pass >= 2 && change < kConvergence) break;
  }
  accumulate(H, bvec, false);
  theta = solve(H, bvec);
  const Eigen::VectorXd theta_cf = theta;
  const Eigen::MatrixXd cov_cf = [&] {
    const Eigen::MatrixXd Hs = scale.asDiagonal() * (H + Eigen::MatrixXd(prior_prec.asDiagonal())) * scale.asDiagonal();
    return Eigen::MatrixXd(scale.asDiagonal() * Hs.ldlt().solve(Eigen::MatrixXd::Identity(p, p)) * scale.asDiagonal());
  }();
  residuals(theta_cf, mom, frc, &out.residual_closed_form, nullptr);
  out.timing.closed_form_s = lap();

  // ---- robust: IRLS, Huber then Tukey ----
  last_step.resize(0);
  int passes = 0;
  bool converged = false;
  for (int it = 0; it < kHuberPasses + kTukeyPasses + kMaxExtraPasses; ++it) {
    const bool tukey = it >= kHuberPasses;
    update_lin(theta);
    if (!tukey) {
      // The noise scales from the Huber passes; held fixed in the Tukey passes (as an
      // MM-estimator holds its scale), or the weights can cycle.
      residuals(theta, mom, frc, nullptr, nullptr);
      sigma_m = std::max(mad_sigma(mom), kMinNoise_N);
      sigma_f = frc.empty() ? 1.0 : std::max(mad_sigma(frc), kMinNoise_N);
    }
    reweigh_accumulate(theta, tukey, H, bvec);
    const Eigen::VectorXd next = damped(solve(H, bvec));
    // Convergence on the quantities reported (M, h); the contact offsets converge
    // linearly through the fixed point and need not be known to a micrometre.
    const double change = ((next - theta).head<4>().cwiseQuotient(scale.head<4>())).cwiseAbs().maxCoeff();
    theta = next;
    ++passes;
    if (!theta.allFinite()) throw NumericalError("the robust fit diverged (non-finite parameters)");
    if (it >= kHuberPasses + kTukeyPasses - 1 && change < kConvergence) {
      converged = true;
      break;
    }
  }
  out.iterations = passes;
  out.converged = converged;
  out.solver_message = converged ? "IRLS converged (Huber " + std::to_string(kHuberPasses) + " passes, then Tukey)"
                                 : "IRLS stopped after " + std::to_string(passes) + " passes without converging";
  update_lin(theta);
  out.noise_hand_force_N = sigma_m;
  out.noise_force_N = out.floor_force_logged ? sigma_f : 0.0;
  out.timing.robust_s = lap();

  // ---- covariance: least squares inflated by the autocorrelation time, and a block sandwich ----
  // One pass over the samples at the final theta: the weighted normal equations, the
  // blocks' scores, the residual series, and the reported residuals.
  H.setZero();
  bvec.setZero();
  mom.clear();
  frc.clear();
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(p, p);  // the data's blocks (the prior is added below)
  // Outliers are judged against the noise scales floored at outlier_floor_N.
  std::vector<double> floored(out.used.size(), kNaN);
  const double floor_m = sigma_m / std::max(sigma_m, opt.outlier_floor_N);
  const double floor_f = sigma_f / std::max(sigma_f, opt.outlier_floor_N);
  std::vector<double> series;  // the weighted whitened residual, first moment row of each sample (time order)
  series.reserve(samples.size());
  double chi2 = 0.0;
  std::size_t nrows = 0;
  {
    Eigen::VectorXd gb = Eigen::VectorXd::Zero(p);
    long block = std::numeric_limits<long>::min();
    const auto flush = [&] {
      if (block != std::numeric_limits<long>::min()) {
        meat.noalias() += gb * gb.transpose();
        ++out.sandwich_blocks;
      }
      gb.setZero();
    };
    const Eigen::Matrix3d J_O = inertia_O(lin);
    for (std::size_t q = 0; q < samples.size(); ++q) {
      const Fit& s = samples[q];
      const long b = static_cast<long>(std::floor((s.t - out.t_s.front()) / opt.block_s));
      if (b != block) {
        flush();
        block = b;
      }
      const Rows r = rows_of(s, bias_cols.empty() ? nullptr : &bias_cols[q], lin, J_O, sigma_m, sigma_f);
      const int k = r.m + r.f;
      const Active& ac = active_of(s);
      const Vec6Max res = residual_of(r, k, ac, theta);
      if (out.instruments) {
        // The instruments' normal equations and estimating function (A_b^T r_a + A_a^T r_b) / 2,
        // from one evaluation of the halves' rows.
        const Rows ra = half_rows(0, q, J_O), rb = half_rows(1, q, J_O);
        if (s.weight != 0.0) add_instrumented_rows(ra, rb, ac, s.weight, H, bvec);
        const Vec6Max res_a = residual_of(ra, k, ac, theta), res_b = residual_of(rb, k, ac, theta);
        for (int a = 0; a < ac.na; ++a)
          gb(ac.global[a]) += s.weight * 0.5 *
                              (rb.A.col(ac.local[a]).head(k).dot(res_a) + ra.A.col(ac.local[a]).head(k).dot(res_b));
      } else {
        if (s.weight != 0.0) add_rows(r, k, ac, s.weight, H, bvec);
        for (int a = 0; a < ac.na; ++a) gb(ac.global[a]) += s.weight * r.A.col(ac.local[a]).head(k).dot(res);
      }
      for (int j = 0; j < r.m; ++j) mom.push_back(res(j) * sigma_m);
      for (int j = 0; j < r.f; ++j) frc.push_back(res(r.m + j) * sigma_f);
      out.residual[s.index] = std::sqrt(res.squaredNorm() / std::max(1, k));
      {
        // The same in units of the noise scales floored at outlier_floor_N (the outliers').
        double f2 = 0.0;
        for (int j = 0; j < k; ++j) f2 += std::pow(res(j) * (j < r.m ? floor_m : floor_f), 2);
        floored[s.index] = std::sqrt(f2 / std::max(1, k));
      }
      series.push_back(std::sqrt(s.weight) * res(0));
      chi2 += s.weight * res.squaredNorm();
      nrows += static_cast<std::size_t>(k);
    }
    flush();
  }
  const Eigen::MatrixXd Hp = H + Eigen::MatrixXd(prior_prec.asDiagonal());
  const Eigen::MatrixXd Hs = scale.asDiagonal() * Hp * scale.asDiagonal();
  const Eigen::MatrixXd Hinv = scale.asDiagonal() * Hs.ldlt().solve(Eigen::MatrixXd::Identity(p, p)) * scale.asDiagonal();
  out.chi2_per_dof = nrows > static_cast<std::size_t>(p) ? chi2 / static_cast<double>(nrows - static_cast<std::size_t>(p)) : kNaN;
  {
    const std::size_t m = series.size();
    double mean = 0.0;
    for (double v : series) mean += v;
    mean /= static_cast<double>(m);
    double c0 = 0.0;
    for (double v : series) c0 += (v - mean) * (v - mean);
    double tau = 1.0;
    for (std::size_t lag = 1; lag < std::min(m, kMaxAutocorrelationLag); ++lag) {
      double c = 0.0;
      for (std::size_t i = lag; i < m; ++i) c += (series[i] - mean) * (series[i - lag] - mean);
      const double rho = c0 > 0 ? c / c0 : 0.0;
      if (lag == 1) out.residual_lag1_autocorrelation = rho;
      if (rho <= 0.0) break;
      tau += 2.0 * rho;
    }
    out.autocorrelation_time = tau;
  }
  const double G = static_cast<double>(out.sandwich_blocks);
  // The data's covariance is itself estimated from G blocks (G - 1 degrees of freedom):
  // its share of the reported variance is scaled so that value +- 1.96 sigma is the t
  // interval, t_0.975(G - 1). A short log is honest this way: 2 blocks give x6.5 in sigma,
  // 12 blocks x1.12, 100 blocks x1.01. The priors' share is known, not scaled.
  const double t_scale = std::pow(student_t_975(std::max(1, static_cast<int>(G) - 1)) / 1.959964, 2);
  out.sigma_small_sample_factor = std::sqrt(t_scale);
  const Eigen::MatrixXd cov_sandwich =
      Hinv * (Eigen::MatrixXd(prior_prec.asDiagonal()) + meat * (t_scale * (G > 1 ? G / (G - 1) : 1.0))) * Hinv;
  const Eigen::MatrixXd cov_inflated = [&] {
    const Eigen::MatrixXd Hi = H / (out.autocorrelation_time * t_scale) + Eigen::MatrixXd(prior_prec.asDiagonal());
    const Eigen::MatrixXd His = scale.asDiagonal() * Hi * scale.asDiagonal();
    return Eigen::MatrixXd(scale.asDiagonal() * His.ldlt().solve(Eigen::MatrixXd::Identity(p, p)) * scale.asDiagonal());
  }();
  // Identifiability: the scaled information of the data alone.
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(scale.asDiagonal() * H * scale.asDiagonal());
    const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(0.0);
    out.singular_values.clear();
    for (int k = p - 1; k >= 0; --k) out.singular_values.push_back(std::sqrt(lam(k)));
    std::ostringstream note;
    int weak = 0;
    for (int k = 0; k < p; ++k) {
      // A direction with scaled sigma (1 / sqrt(lambda)) above the threshold: the data
      // pin it to no better than half its physical scale.
      if (lam(k) * opt.undetermined_share * opt.undetermined_share < 1.0) {
        if (weak++ < 3) {
          note << (weak > 1 ? "; " : "") << "[";
          for (int j = 0; j < std::min(p, 4); ++j) note << (j ? ", " : "") << std::round(es.eigenvectors()(j, k) * 1e3) / 1e3;
          note << (p > 4 ? ", ..." : "") << "]";
        }
      }
    }
    out.null_space_dimension = weak;
    out.null_space_note = weak == 0 ? "every direction of (M, Mc, ...) is determined by the data"
                                    : std::to_string(weak) + " direction(s) of (M, Mc, ...) determined only by the weak priors: " + note.str();
  }
  out.timing.covariance_s = lap();
  {
    double ss = 0;
    for (double r : mom) ss += r * r;
    out.residual_rms = mom.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(mom.size()));
    for (std::size_t i = 0; i < out.used.size(); ++i)  // the fitted rows
      if (out.used[i] && floored[i] > opt.outlier_sigma) {
        out.outlier[i] = true;
        ++out.outliers;
      }
  }

  // ---- the reported quantities ----
  std::vector<std::string> vertex_names;
  for (const auto& [v, k] : vertex_samples) vertex_names.emplace_back(models::to_string(static_cast<Vertex>(v)));
  std::string mass_sources;
  {
    std::vector<std::string> src;
    if (vertex_samples.size() >= 2)
      src.push_back("the moment balances about " + std::to_string(vertex_samples.size()) + " pivot vertices (" +
                    join(vertex_names) + ")");
    if (out.floor_force_logged) src.push_back("the force plate's vertical balance");
    if (opt.mass_prior)
      src.push_back("the prior " + fmt(opt.mass_prior->mass_kg) + " +- " + fmt(opt.mass_prior->sigma_kg) + " kg");
    if (src.empty()) src.push_back("the object's accelerations");
    mass_sources = join(src);
  }
  const std::string mass_missing =
      opt.estimate_hand_bias
          ? std::string("with the hand-sensor biases estimated, a constant vertical bias at a grasp point fixed on the "
                        "object is indistinguishable from mass at that point: the mass needs a prior (--mass-prior)")
          : "the log pivots on " + (vertex_names.empty() ? std::string("no single vertex") : join(vertex_names)) +
                (vertex_names.size() == 1 ? " only" : "") +
                ", with no force plate (fo_*) and no --mass-prior: the moment balance about one vertex determines "
                "M (c - v), not M and c apart (the direction dM = 1, d(Mc) = v leaves it unchanged). A second pivot "
                "vertex, a force plate or a prior determines M";
  double inflation = 1.0;
  // Variance of q = grad . theta: the larger of the two covariances.
  const auto variance = [&](const Eigen::VectorXd& gr, const Eigen::MatrixXd* C_plain) {
    if (C_plain) return double(gr.transpose() * (*C_plain) * gr);
    const double vi = gr.transpose() * cov_inflated * gr, vs = gr.transpose() * cov_sandwich * gr;
    const double vl = gr.transpose() * Hinv * gr;
    const double v = std::max(vi, vs);
    if (vl > 0) inflation = std::max(inflation, std::sqrt(v / vl));
    return v;
  };
  const auto fill = [&](Solution& sol, const Eigen::VectorXd& th, const Eigen::MatrixXd* C_plain) {
    Eigen::VectorXd gm = Eigen::VectorXd::Zero(p);
    gm(0) = 1.0;
    sol.mass.std = std::sqrt(std::max(0.0, variance(gm, C_plain)));
    // With the hand-sensor biases estimated, a constant vertical bias at a grasp point is
    // mass at that point (in the moment and in a force plate's balance alike): the mass
    // is then the prior's, never the log's.
    const bool bias_confounds = opt.estimate_hand_bias && !opt.mass_prior;
    const bool mass_determined = sol.mass.std < opt.undetermined_share * M_ref && th(0) > 0.0 && !bias_confounds;
    sol.mass.identifiable = mass_determined;
    sol.mass_fit_kg = mass_determined ? th(0) : kNaN;
    // Determined: reported with its sigma, and precise or not (coarse is not unknown).
    const double mass_limit = opt.max_sigma_mass_share * std::abs(th(0));
    sol.mass.precise = !(opt.max_sigma_mass_share > 0.0) || sol.mass.std <= mass_limit;
    if (mass_determined) {
      sol.mass.value = th(0);
      sol.mass.reason = "determined by " + mass_sources;
      if (!sol.mass.precise)
        sol.mass.reason += ", to sigma " + fmt(sol.mass.std) + " kg: coarser than the " + fmt(mass_limit) + " kg (" +
                           fmt(100.0 * opt.max_sigma_mass_share) + " %) a precise mass needs (max_sigma_mass_share)";
    } else {
      sol.mass.precise = false;
      sol.mass.reason = bias_confounds || th(0) > 0.0 ? mass_missing + " (sigma " + fmt(sol.mass.std) + " kg)"
                                                      : "the fit's mass is not positive: the model does not fit this log";
    }
    sol.com.identifiable = true;
    std::vector<int> coarse;  // determined components coarser than the precision limits
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      Eigen::VectorXd gc = Eigen::VectorXd::Zero(p);
      gc(0) = -th(1 + k) / (th(0) * th(0));
      gc(1 + k) = 1.0 / th(0);
      sol.com.std[kk] = std::sqrt(std::max(0.0, variance(gc, C_plain)));
      const bool determined = mass_determined && sol.com.std[kk] < opt.undetermined_share * L_ref;
      const double limit = k < 2 ? opt.max_sigma_com_horizontal_m : opt.max_sigma_com_vertical_m;
      const bool precise = determined && (!(limit > 0.0) || sol.com.std[kk] <= limit);
      if (determined && !precise) coarse.push_back(k);
      sol.com.component_identifiable[kk] = determined;
      sol.com.component_precise[kk] = precise;
      if (determined) sol.com.value[kk] = th(1 + k) / th(0);
      sol.com.identifiable = sol.com.identifiable && determined;
    }
    std::string coarse_why;
    for (int k : coarse) {
      const double limit = k < 2 ? opt.max_sigma_com_horizontal_m : opt.max_sigma_com_vertical_m;
      coarse_why += std::string(coarse_why.empty() ? "" : "; ") + "c_" + "xyz"[k] + " to sigma " +
                    fmt(1e3 * sol.com.std[static_cast<std::size_t>(k)]) + " mm, coarser than the " + fmt(1e3 * limit) +
                    " mm a precise " + (k < 2 ? "horizontal" : "vertical") + " CoM needs";
    }
    if (!coarse_why.empty()) coarse_why += " (max_sigma_com_horizontal_m, max_sigma_com_vertical_m)";
    sol.com.reason = !mass_determined ? "needs the mass: " + sol.mass.reason
                     : sol.com.identifiable
                         ? "c = (M c) / M, both determined" + (coarse.empty() ? std::string() : "; " + coarse_why)
                         : "a component leaves no moment in this log (the object was not turned about an axis that "
                           "moves it): its sigma exceeds half the object's size" +
                               (coarse.empty() ? std::string() : "; " + coarse_why);
    sol.first_moments.clear();
    for (const auto& [v, count] : vertex_samples) {
      FirstMoment fm;
      fm.vertex = static_cast<Vertex>(v);
      fm.samples = count;
      const Eigen::Vector3d v_O = models::vertex_position_O(box, fm.vertex);
      fm.value.identifiable = true;
      for (int k = 0; k < 3; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        Eigen::VectorXd gf = Eigen::VectorXd::Zero(p);
        gf(0) = -v_O(k);
        gf(1 + k) = 1.0;
        fm.value.std[kk] = std::sqrt(std::max(0.0, variance(gf, C_plain)));
        const bool ok = fm.value.std[kk] < opt.undetermined_share * M_ref * L_ref;
        fm.value.component_identifiable[kk] = fm.value.component_precise[kk] = ok;
        if (ok) fm.value.value[kk] = th(1 + k) - th(0) * v_O(k);
        fm.value.identifiable = fm.value.identifiable && ok;
      }
      fm.value.reason = fm.value.identifiable
                            ? "the moment balance about " + std::string(models::to_string(fm.vertex)) + " over " +
                                  std::to_string(count) + " samples"
                            : "a component leaves no moment about " + std::string(models::to_string(fm.vertex)) +
                                  " in this log (the object was not turned enough about it)";
      sol.first_moments.push_back(fm);
    }
    if (L.bias >= 0) {
      for (int hnd = 0; hnd < 2; ++hnd) {
        VectorEstimate b;
        b.identifiable = true;
        for (int k = 0; k < 3; ++k) {
          const auto kk = static_cast<std::size_t>(k);
          Eigen::VectorXd gb = Eigen::VectorXd::Zero(p);
          gb(L.bias + 3 * hnd + k) = 1.0;
          b.std[kk] = std::sqrt(std::max(0.0, variance(gb, C_plain)));
          // Determined: better than a tenth of the weak prior.
          const bool ok = b.std[kk] < 0.1 * kWeakBiasPrior_N;
          b.component_identifiable[kk] = ok;
          if (ok) b.value[kk] = th(L.bias + 3 * hnd + k);
          b.identifiable = b.identifiable && ok;
        }
        b.reason = b.identifiable ? "the hand moments over the log's varying lever arms"
                                  : "a component is confounded with the mass or the other hand's bias in this log";
        (hnd == 0 ? sol.bias_right : sol.bias_left) = b;
      }
    }
    sol.contact_offsets.clear();
    for (int f = 0; f < kFeatures; ++f) {
      const int c0 = L.feature[static_cast<std::size_t>(f)];
      if (c0 < 0) continue;
      ContactOffset co;
      co.feature = feature_name(f);
      co.samples = feature_samples[static_cast<std::size_t>(f)];
      for (int k = 0; k < 3; ++k) {
        Eigen::VectorXd gd = Eigen::VectorXd::Zero(p);
        gd(c0 + k) = 1.0;
        co.value_m(k) = th(c0 + k);
        co.std_m(k) = std::sqrt(std::max(0.0, variance(gd, C_plain)));
      }
      sol.contact_offsets.push_back(co);
    }
  };
  fill(out.closed_form, theta_cf, &cov_cf);
  fill(out.robust, theta, nullptr);
  // What an addition to the log would bring, from this log's information of (M, h) (its
  // moment rows at unit noise, fe.info_log): each quantity's reported sigma times the
  // least-squares ratio with the addition's information (already in 1 / noise^2) added.
  // The CoM's gradient at the fit's mass, or the nominal one where the fit has none.
  const Eigen::Vector4d prior4 = prior_prec.head<4>();
  const Eigen::Vector4d sc4 = scale.head<4>();
  const auto cov4 = [&](const Eigen::Matrix4d& info) {
    const Eigen::Matrix4d Hs = sc4.asDiagonal() * (info + Eigen::Matrix4d(prior4.asDiagonal())) * sc4.asDiagonal();
    return Eigen::Matrix4d(sc4.asDiagonal() * Hs.ldlt().solve(Eigen::Matrix4d::Identity()) * sc4.asDiagonal());
  };
  const Eigen::Matrix4d info_now = fe.info_log / (sigma_m * sigma_m);
  const Eigen::Matrix4d C_now = cov4(info_now);
  const std::array<double, 4> sigma_now = {out.robust.mass.std, out.robust.com.std[0], out.robust.com.std[1], out.robust.com.std[2]};
  const double M_grad = theta(0) > 0.05 * M_ref ? theta(0) : M_ref;
  const Eigen::Vector3d h_grad = theta(0) > 0.05 * M_ref ? Eigen::Vector3d(theta.segment<3>(1)) : Eigen::Vector3d(M_ref * box.p_OOcm_O);
  // The log's own rows count with the inflation their sigma has (correlated residuals: the
  // reported sigma over the least-squares one, per quantity); an addition's rows as white
  // noise (a plate's or a lift's forces: the sensors' noise alone).
  const auto predict = [&](const Eigen::Matrix4d& info_add, bool white) {
    std::array<double, 4> sg{};
    for (int q = 0; q < 4; ++q) {
      Eigen::Vector4d gq = Eigen::Vector4d::Zero();
      if (q == 0) {
        gq(0) = 1.0;
      } else {
        gq(0) = -h_grad(q - 1) / (M_grad * M_grad);
        gq(q) = 1.0 / M_grad;
      }
      const auto qq = static_cast<std::size_t>(q);
      const double vk = gq.dot(C_now * gq);
      const double infl2 = vk > 0 ? std::max(1.0, sigma_now[qq] * sigma_now[qq] / vk) : 1.0;
      const double vf = gq.dot(cov4((info_now + (white ? Eigen::Matrix4d::Zero() : info_add)) / infl2 +
                                    (white ? info_add : Eigen::Matrix4d::Zero())) * gq);
      sg[qq] = vk > 0 && vf >= 0 ? std::sqrt(vf) : kNaN;
      // Undetermined with the addition too: NaN.
      if (!(sg[qq] < opt.undetermined_share * (q == 0 ? M_ref : L_ref))) sg[qq] = kNaN;
    }
    return sg;
  };
  static const char* kNames[4] = {"M", "c_x", "c_y", "c_z"};
  const auto say = [&](int q, double v) {
    return std::isfinite(v) ? fmt(q == 0 ? v : 1e3 * v) + (q == 0 ? " kg" : " mm") : std::string("undetermined");
  };
  const auto reported_sigma = [&](int q) {
    const bool known = q == 0 ? out.robust.mass.value.has_value() : out.robust.com.value[static_cast<std::size_t>(q - 1)].has_value();
    return known ? sigma_now[static_cast<std::size_t>(q)] : kNaN;
  };
  if (!out.hand_couples_logged && out.couples.samples_left_out > 0) {
    // The cost of the rows left out: sigma of each quantity with them put back.
    IdentifySummary::Couples& cp = out.couples;
    cp.sigma_if_logged = predict((cp.info_full - cp.info_kept) / (sigma_m * sigma_m), false);
    std::string effect;
    for (int q = 0; q < 4; ++q) {
      cp.sigma[static_cast<std::size_t>(q)] = reported_sigma(q);
      effect += std::string(q ? ", " : "") + "sigma(" + kNames[q] + ") " + say(q, cp.sigma[static_cast<std::size_t>(q)]) +
                " -> " + say(q, cp.sigma_if_logged[static_cast<std::size_t>(q)]);
    }
    cp.warning = "the palm couples (rh_t*, lh_t*) are not logged: a palm's torsion about its face's normal (its "
                 "friction's moment, up to mu f_n times the palm's radius) is unknown, so the moment about the touching "
                 "palms' normals is left out of " + std::to_string(cp.samples_left_out) +
                 " samples' balance; logged, they would bring " + effect +
                 " (predicted from this log's information)";
  }
  // Advice, where the mass or a CoM component is undetermined or coarse: the sigma each
  // addition to the log would bring, predicted from this log's information.
  const bool all_precise = out.robust.mass.precise && out.robust.com.component_precise[0] &&
                           out.robust.com.component_precise[1] && out.robust.com.component_precise[2];
  if (!all_precise) {
    const double g2 = opt.gravity_mps2 * opt.gravity_mps2;
    const auto add_advice = [&](const std::string& what, const Eigen::Matrix4d& info_add, bool white) {
      IdentifySummary::Advice a;
      a.addition = what;
      a.sigma = predict(info_add, white);
      for (int q = 0; q < 4; ++q) a.sigma_now[static_cast<std::size_t>(q)] = reported_sigma(q);
      out.advice.push_back(a);
    };
    if (!out.floor_force_logged) {
      // A force plate under the object: its balance f_o + f_r + f_l = M (a - g) + K h on
      // every sample used (their regressors, fe.info_plate) and on those resting on a face
      // (static: M g alone), at the noise of three sensors like the wrists' (the plate's and
      // the two hands'): 3 sigma^2.
      Eigen::Matrix4d info = fe.info_plate;
      info(0, 0) += static_cast<double>(out.excluded_face) * g2;
      add_advice("log a force plate under the object (fo_*, at the wrists' noise)", info / (3.0 * sigma_m * sigma_m), true);
    }
    if (!out.hand_couples_logged && out.couples.samples_left_out > 0)
      add_advice("log the palm couples (rh_t*, lh_t*)", (out.couples.info_full - out.couples.info_kept) / (sigma_m * sigma_m),
                 false);
    if (out.t_s.size() > 1) {
      // A 0.5 s lift by both hands, at the log's rate: the object's weight on the two
      // wrists alone, M g = -(f_r + f_l) (noise 2 sigma^2), on every sample of it.
      const double rate = static_cast<double>(out.t_s.size() - 1) / std::max(out.t_s.back() - out.t_s.front(), 1e-9);
      Eigen::Matrix4d info = Eigen::Matrix4d::Zero();
      info(0, 0) = kLiftAdvice_s * rate * g2 / (2.0 * sigma_m * sigma_m);
      add_advice("lift the object clear of the floor with both hands for 0.5 s", info, true);
    }
  }
  out.sigma_inflation = inflation;

  // The correlation of x = (M, c) (delta method on the sandwich), for the bounds.
  if (std::isfinite(out.robust.mass_fit_kg)) {
    Eigen::Matrix<double, 4, Eigen::Dynamic> Jx = Eigen::MatrixXd::Zero(4, p);
    Jx(0, 0) = 1.0;
    for (int k = 0; k < 3; ++k) {
      Jx(1 + k, 0) = -theta(1 + k) / (theta(0) * theta(0));
      Jx(1 + k, 1 + k) = 1.0 / theta(0);
    }
    const Eigen::Matrix4d Cx = Jx * cov_sandwich * Jx.transpose();
    const Eigen::Vector4d d = Cx.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    corr_x = d.asDiagonal() * Cx * d.asDiagonal();
  }
  out.orientation_noise_rad = fe.orientation_noise_rad();
  return out;
}

}  // namespace

// ---- physical consistency: M > 0 and the CoM inside the object's box ----
void apply_constraints(IdentifySummary& out, const Eigen::Matrix4d& corr_x, const models::BoxObject& box,
                       const IdentifyOptions& opt) {
  Solution& sol = out.robust;
  const double M_ref = box.mass_kg;
  const Eigen::Vector3d half(0.5 * box.size_m.x(), 0.5 * box.size_m.y(), 0.5 * box.size_m.z());
  // The mass is bounded whenever the fit determined it.
  if (sol.mass.value || std::isfinite(sol.mass_fit_kg)) {
    Eigen::Vector4d sd(sol.mass.std, sol.com.std[0], sol.com.std[1], sol.com.std[2]);
    sd = sd.cwiseMax(1e-300);
    const Eigen::Matrix4d Cx = sd.asDiagonal() * corr_x * sd.asDiagonal();
    Eigen::Vector4d x0(sol.mass.value.value_or(sol.mass_fit_kg), 0, 0, 0);
    for (int k = 0; k < 3; ++k) x0(1 + k) = sol.com.value[static_cast<std::size_t>(k)].value_or(0.0);
    Eigen::Vector4d lo, hi;
    lo << 1e-6 * M_ref, -half.x() - opt.com_margin_m, -half.y() - opt.com_margin_m, -opt.com_margin_m;
    hi << std::numeric_limits<double>::infinity(), half.x() + opt.com_margin_m, half.y() + opt.com_margin_m,
        box.size_m.z() + opt.com_margin_m;
    double worst = 0.0;
    int worst_k = -1;
    for (int k = 0; k < 4; ++k) {
      if (k > 0 && !sol.com.component_identifiable[static_cast<std::size_t>(k - 1)]) continue;
      const double excess = std::max(lo(k) - x0(k), x0(k) - hi(k));
      if (excess > 0 && excess / sd(k) > worst) {
        worst = excess / sd(k);
        worst_k = k;
      }
    }
    std::string detail = "the unconstrained estimate inside the bounds (M > 0, the CoM in the object's box)";
    if (worst_k >= 0) {
      // The bounded answer: the Mahalanobis-nearest (M, c) within the box (Ceres, bounds).
      Eigen::Matrix4d info = Cx.ldlt().solve(Eigen::Matrix4d::Identity());
      info = 0.5 * (info + info.transpose());
      Mahalanobis* cost = new Mahalanobis{Eigen::Matrix4d(info.llt().matrixU()), x0};
      double x[4] = {std::clamp(x0(0), lo(0), hi(0)), std::clamp(x0(1), lo(1), hi(1)), std::clamp(x0(2), lo(2), hi(2)),
                     std::clamp(x0(3), lo(3), hi(3))};
      ceres::Problem problem;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Mahalanobis, 4, 4>(cost), nullptr, x);
      for (int k = 0; k < 4; ++k) {
        if (k > 0 && !sol.com.component_identifiable[static_cast<std::size_t>(k - 1)]) {
          lo(k) = -std::numeric_limits<double>::infinity();
          hi(k) = std::numeric_limits<double>::infinity();
        }
        if (std::isfinite(lo(k))) problem.SetParameterLowerBound(x, k, lo(k));
        if (std::isfinite(hi(k))) problem.SetParameterUpperBound(x, k, hi(k));
      }
      ceres::Solver::Options so;
      so.linear_solver_type = ceres::DENSE_QR;
      so.logging_type = ceres::SILENT;
      so.max_num_iterations = 200;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      static const char* names[4] = {"M", "c_x", "c_y", "c_z"};
      detail = std::string("the unconstrained ") + names[worst_k] + " = " + fmt(x0(worst_k)) + " is " + fmt(worst) +
               " sigma outside its bound [" + fmt(lo(worst_k)) + ", " + fmt(hi(worst_k)) + "]";
      if (worst <= opt.constraint_sigma && summary.IsSolutionUsable()) {
        if (sol.mass.value) sol.mass.value = x[0];
        for (int k = 0; k < 3; ++k)
          if (sol.com.component_identifiable[static_cast<std::size_t>(k)]) sol.com.value[static_cast<std::size_t>(k)] = x[1 + k];
        detail += "; within " + fmt(opt.constraint_sigma) + " sigma: reported the nearest physical answer";
      } else {
        const std::string why = "the log's forces put the unconstrained " + std::string(names[worst_k]) + " at " +
                                fmt(x0(worst_k)) + ", " + fmt(worst) +
                                " sigma outside the physical bounds: the model does not fit this log";
        if (worst_k == 0) {
          sol.mass.value.reset();
          sol.mass.identifiable = sol.mass.precise = false;
          sol.mass.reason = why;
        }
        for (int k = 0; k < 3; ++k) {
          sol.com.value[static_cast<std::size_t>(k)].reset();
          sol.com.component_identifiable[static_cast<std::size_t>(k)] = false;
          sol.com.component_precise[static_cast<std::size_t>(k)] = false;
        }
        sol.com.identifiable = false;
        sol.com.reason = why;
      }
    }
    out.checks.push_back(make_check("identify: mass positive and CoM inside the object", worst, Check::Relation::AtMost,
                                    opt.constraint_sigma, "sigma", detail));
  }
  out.checks.push_back(make_check("identify: robust fit converged", out.converged ? 1.0 : 0.0, Check::Relation::AtLeast,
                                  1.0, "", out.solver_message));
}

}  // namespace

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What a failed check withholds: every value of the solution, with the reason.
void withhold(Solution& sol, const std::string& why) {
  sol.mass_fit_kg = kNaN;
  sol.mass.value.reset();
  sol.mass.identifiable = sol.mass.precise = false;
  sol.mass.reason = why;
  const auto clear = [&](VectorEstimate& v) {
    for (auto& x : v.value) x.reset();
    v.component_identifiable = v.component_precise = {false, false, false};
    v.identifiable = false;
    v.reason = why;
  };
  clear(sol.com);
  for (auto& fm : sol.first_moments) clear(fm.value);
  for (auto* b : {&sol.bias_right, &sol.bias_left})
    if (*b) clear(**b);
  sol.contact_offsets.clear();
}

// The fit and its checks, from the front end's samples.
IdentifySummary identify_from(FrontEnd& fe, const models::Scenario& sc, const IdentifyOptions& opt) {
  Eigen::Matrix4d corr = Eigen::Matrix4d::Identity();
  IdentifySummary out = identify_core(fe, sc, opt, corr);
  // Errors in variables: the logged orientation enters the regressors (the attitude in
  // the gravity moment, the rates in the inertial terms). Plain least squares is biased
  // by its noise far beyond its own sigma (the family's hardware logs at 0.5 deg: mass
  // -5 % at -6 sigma; SIMEX and a corrected score were tried and did not remove it); the
  // split-sample instruments (IdentifyOptions::errors_in_variables) do, up to the level
  // where the half-rate pose fits stop following the motion. Above the limit of the
  // estimator in use the mass and the CoM are not reported: null, with the reason.
  const double orientation_limit = out.instruments ? opt.max_orientation_noise_rad : opt.max_orientation_noise_plain_rad;
  if (out.orientation_noise_rad > orientation_limit) {
    const std::string why = "the logged orientation scatters by " + fmt(out.orientation_noise_rad * 1e3) +
                            " mrad per sample about its smoothed path (more than the " +
                            fmt(orientation_limit * 1e3) +
                            " mrad this fit tolerates): the errors in variables bias the mass and CoM beyond their "
                            "sigma. A smoother or faster pose log (or a fused estimate) is needed" +
                            std::string(out.instruments ? "" : "; errors_in_variables (the instruments) is off");
    withhold(out.robust, why);
    withhold(out.closed_form, why);
    out.advice.clear();
    out.checks.push_back(make_check("identify: orientation noise of the log within what the fit tolerates",
                                    out.orientation_noise_rad, Check::Relation::AtMost, orientation_limit,
                                    "rad", why));
  }
  // A check of the fit against the log: failed, it withholds every value (the closed
  // form's too), with what it found and what that means.
  const auto gate = [&](const std::string& name, double value, double limit, const std::string& unit,
                        const std::string& detail, const std::string& meaning) {
    if (value > limit) {
      withhold(out.robust, detail + ": " + meaning);
      withhold(out.closed_form, detail + ": " + meaning);
      out.advice.clear();  // what more data would bring is moot where the model does not fit
    }
    out.checks.push_back(make_check(name, value, Check::Relation::AtMost, limit, unit, detail));
  };
  // Structured residuals: a fit that leaves many samples far off is fitting part of the
  // log (a redescending loss keeps a subset) while the rest moves otherwise: its sigma,
  // from the kept samples, does not cover its error (the robot-like family's chattering
  // logs: 4-25 sigma off at 6-41 % outliers).
  if (out.samples_used >= opt.min_samples) {
    const double share = static_cast<double>(out.outliers) / static_cast<double>(out.samples_used);
    gate("identify: the residuals are the sensors' noise (share of outliers)", share, opt.max_outlier_share, "share",
         fmt(100.0 * share) + " % of the " + std::to_string(out.samples_used) + " samples used lie beyond " +
             fmt(opt.outlier_sigma) + " noise scales of the fit (expected: a few in 10^4 for sensor noise, spikes already removed)",
         "the log holds a motion the model does not describe (a limit cycle, a hand slipping, a contact transient), and "
         "the sigma of what fits does not cover the rest");
  }
  // The residuals' spread against the wrist sensors' own noise (the tare's samples, where
  // the hands touch nothing): a fit whose residuals are many times the sensors' noise is
  // fitting a log whose forces hold what the model does not describe, though no sample
  // stands out (a limit cycle as wide as the noise scale it sets).
  {
    double sensor = 0.0;
    int hands = 0;
    for (const auto* t : {&out.tare_right, &out.tare_left})
      if (t->applied) sensor += t->noise_N, ++hands;
    if (hands > 0 && out.samples_used >= opt.min_samples) {
      sensor = std::max(sensor / hands, opt.outlier_floor_N);
      const double ratio = out.noise_hand_force_N / sensor;
      gate("identify: the residuals are the sensors' noise (spread against the tare's)", ratio, opt.max_residual_noise_ratio,
           "",
           "the fit's residuals spread " + fmt(out.noise_hand_force_N) + " N (MAD), " + fmt(ratio) +
               " times the wrist sensors' noise (" + fmt(sensor) +
               " N: on the samples where the hands touch nothing, at least outlier_floor_N)",
           "the log's forces hold a motion the model does not describe (a limit cycle, a hand slipping), and the sigma "
           "does not cover what it does to the fit");
    }
  }
  // A robust fit that did not converge: nothing that depends on it is given.
  if (!out.converged && out.samples_used >= opt.min_samples) {
    withhold(out.robust, out.solver_message + ": the robust estimate depends on where the iterations stopped");
    out.advice.clear();
  }
  apply_constraints(out, corr, sc.object, opt);
  // The closed form (plain weighted least squares, no robust loss, its sigma uncorrected for
  // correlated residuals) is a diagnostic beside the robust fit, never an estimate to use:
  // on robot-like logs it is 5-35 sigma off.
  out.closed_form.diagnostic = true;
  const std::string cf_why = "diagnostic only: plain least squares, no robust loss, its sigma uncorrected for "
                             "correlated residuals; use the robust estimate";
  out.closed_form.mass.identifiable = out.closed_form.mass.precise = false;
  out.closed_form.mass.reason = cf_why;
  const auto diag = [&](VectorEstimate& v) {
    v.identifiable = false;
    v.component_identifiable = v.component_precise = {false, false, false};
    v.reason = cf_why;
  };
  diag(out.closed_form.com);
  for (auto& fm : out.closed_form.first_moments) diag(fm.value);
  for (auto* b : {&out.closed_form.bias_right, &out.closed_form.bias_left})
    if (*b) diag(**b);
  return out;
}

}  // namespace

IdentifySummary identify_object(const models::Trace& log, const models::Scenario& sc, const IdentifyOptions& opt) {
  init_logging();
  if (const std::string e = opt.validate(); !e.empty()) throw std::invalid_argument("identify options: " + e);
  PIVOTAL_DEMAND_MSG(log.first_row == 0, "identify_object: a whole log");
  models::check_positions(log, models::position_columns());
  const auto t0 = std::chrono::steady_clock::now();
  FrontEnd fe(sc, opt, log.names, log.source);
  fe.set_rows(log.rows());
  if (log.rows() > 0) {
    // One segment, the whole log: its analysis serves both passes (the instruments' half
    // poses added once the tare's pass has found the log needs them).
    FrontEnd::Analysis a = fe.analyse(log);
    fe.tare_segment(log, a, 0, log.rows());
    fe.finish_tare();
    if (fe.out.instruments) fe.add_halves(log, a);
    fe.sample_segment(log, a, 0, log.rows());
  }
  fe.select_s = seconds_since(t0);
  return identify_from(fe, sc, opt);
}

IdentifySummary identify_log_file(const std::filesystem::path& path, const models::Scenario& sc,
                                  const IdentifyOptions& opt, const models::TraceReadOptions& read,
                                  std::size_t segment_rows) {
  init_logging();
  if (const std::string e = opt.validate(); !e.empty()) throw std::invalid_argument("identify options: " + e);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<FrontEnd> fe;
  // Pass 1: the tare (and every value checked, the rows counted).
  const auto pass = [&](bool tare) {
    std::optional<models::TraceSegments> segments;  // the one windowed scan (models/trace_segments.h)
    const models::TraceScan scan = models::scan_trace_file(path, read, [&](const models::Trace& block) {
      if (!fe) fe.emplace(sc, opt, block.names, block.source);
      if (!segments)
        segments.emplace(segment_rows, fe->context_s(), fe->context_rows(), [&](const models::Trace& s, std::size_t lo, std::size_t hi) {
          const FrontEnd::Analysis a = fe->analyse(s, !tare);
          if (tare) fe->tare_segment(s, a, lo, hi);
          else fe->sample_segment(s, a, lo, hi);
        });
      if (tare) models::check_positions(block, models::position_columns());
      segments->add(block);
    });
    if (scan.stopped) throw Interrupted("while reading the log");
    if (segments) segments->finish();
    return scan.rows;
  };
  const std::size_t rows = pass(true);
  fe->finish_tare();
  fe->set_rows(rows);
  if (pass(false) != rows) throw InputError(path.string(), 0, 0, "changed while it was read (expected the same rows twice)");
  fe->select_s = seconds_since(t0);
  return identify_from(*fe, sc, opt);
}

}  // namespace pivotal::estimation
