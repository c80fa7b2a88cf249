// Identification of the object's mass and centre of mass from force logs.
//
// Model: the object's Newton-Euler equations on its floor contact. About the point v
// where the floor's reaction acts (the logged contact point, or the vertex / edge line
// the pose says touches) the floor force has no moment, and the balance is linear in
// theta = (M, h = M c) (and the hand-sensor biases, when estimated):
//   sum_i (p_i - v) x (f_i - b_i) + tau = I_O alpha + w x I_O w + R h x (a_O - g)
//                                     + (p_O - v) x [M (a_O - g) + alpha x R h + w x (w x R h)],
// with the pose's motion (w, alpha, a_O) from a smoothing differentiator
// (analysis/motion.h) and the inertia about the origin I_O from the nominal shape (a
// uniform box about the current CoM estimate, scaled by the current mass: a fixed point,
// two or three passes). On an edge only the component along the edge line holds; about a
// logged centre of pressure on an edge or face, the horizontal components. A force plate
// adds f_o + sum_i (f_i - b_i) = M (a_O - g) + alpha x R h + w x (w x R h) on every sample.
// Without a logged contact point the reaction acts a few mm beside the geometric vertex
// (rounded corners, floor sink): an offset delta per contact feature, prior N(0, s^2),
// adds (R delta) x f_o to the moment, f_o from Newton at the current estimate; where the
// log cannot separate it from the CoM, its prior carries into sigma.
//
// Robustness: wrist-force spikes are removed first by a Hampel filter on each channel
// (running median and MAD), then an iteratively reweighted fit, Huber from the cleaned
// least squares, then Tukey's biweight (redescending: a sample far off has no
// influence). Sensor offsets are tared on the samples where a hand is clear of the object.
//
// Uncertainty: residuals of a log are correlated in time (force filters, unmodelled
// dynamics) and not identically distributed, so the reported sigma is the larger of (a)
// the whitened least-squares covariance inflated by the residuals' integrated
// autocorrelation time (n / n_eff) and (b) a block sandwich (cluster-robust) covariance
// over blocks of block_s seconds, which also covers heteroscedasticity and errors that
// vary from phase to phase.
//
// What a log determines: about one vertex, the direction (dM = 1, dh = v_O) leaves m_v
// unchanged, so only m_v is identifiable, not M and c apart; a second pivot vertex gives
// M through m_1 - m_2 = M (v_2 - v_1); a force plate gives M through the vertical force
// balance; a prior on M gives it directly. Weak priors (mass 5 x nominal, CoM 5 object
// sizes) keep every direction finite; a quantity whose sigma exceeds half its physical
// scale (half the nominal mass, half the object's largest size) is not identifiable:
// its value is null, with the reason.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "pivotal/analysis/contact.h"
#include "pivotal/analysis/motion.h"
#include "pivotal/analysis/tare.h"
#include "pivotal/models/check.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::estimation {

struct MassPrior {
  double mass_kg = 0.0;
  double sigma_kg = 0.0;
};

struct IdentifyOptions {
  std::optional<MassPrior> mass_prior;
  bool estimate_hand_bias = false;       // constant world-frame bias per hand force sensor (weak prior)
  analysis::ContactOptions contact;      // which samples are single-vertex / edge contact
  analysis::MotionOptions motion;        // the smoothing differentiator of the pose
  bool dynamics = true;                  // Newton-Euler terms; false: the quasi-static balance
  // Errors in variables: the pose enters the regressors (the attitude in the gravity
  // moment, the rates in the inertial terms), and its noise biases plain least squares far
  // beyond its sigma (measured on the family: 0.5 deg per sample, mass -5 % at -6 sigma,
  // CoM height -5 sigma). With split-sample instruments the normal equations pair the rows
  // built from the even rows' pose fit with those from the odd rows' (independent noise):
  // E[A_odd^T A_even] = A^T A, so the noise no longer biases. On: the instruments where the
  // log's orientation noise is above max_orientation_noise_plain_rad (below it the plain
  // fit's bias is under a quarter of its sigma, and its precision is kept); off: plain
  // least squares always.
  bool errors_in_variables = true;
  // Above this orientation noise of the log (rad per sample, estimated from the scatter
  // about the pose fits) the mass and CoM are null. With the instruments: 2 deg (0.035 rad),
  // beyond which the half-rate fits' noise (~10 mrad smoothed) swamps a 5 deg incline; without
  // them 0.3 mrad (at 0.87 mrad the bias already reaches 2 sigma).
  double max_orientation_noise_rad = 0.035;
  double max_orientation_noise_plain_rad = 3e-4;
  // Optionally leave out samples whose object angular acceleration (smoothed pose) exceeds
  // this (rad/s^2). 0: every sample (the dynamics are in the model).
  double max_angular_acceleration_radps2 = 0.0;
  // Tare: a hand whose contact point is this far outside the object is not touching it,
  // and its sensor reads its offset; with at least tare_min_samples such samples the
  // median is subtracted from every sample of that hand.
  bool tare = true;
  double tare_clearance_m = 0.02;
  // The log against the scenario's box: a hand that pushes with at least
  // contact_check_force_N (20 times the family's 0.5 N wrist noise, over any sensor bias
  // the tare would remove) must have its logged contact point within contact_check_m of the
  // box's surface (the tare's clearance: a hand further off is not touching); otherwise
  // the scenario's object is not the logged one, and the log is refused (exit 2) at the
  // first such sample. 0: off.
  double contact_check_force_N = 10.0;
  double contact_check_m = 0.02;
  std::size_t tare_min_samples = 20;
  // Prior on the floor reaction's offset from the geometric vertex when no contact point
  // is logged: rounded corners and the floor's sink, a few mm.
  double contact_offset_sigma_m = 3e-3;
  double gravity_mps2 = kStandardGravity_mps2;
  std::size_t min_samples = 50;          // fewer usable samples: nothing is identifiable (not an input error)
  // Hampel filter on each hand-force channel: a sample further than k MAD-sigmas + floor
  // from the running median of +-half_window rows is a spike. 6 sigma + 1 N: no false
  // alarm on 0.5 N Gaussian noise over 10^6 samples, and a 15 N spike is caught.
  int hampel_half_window = 5;
  double hampel_k = 6.0;
  double hampel_floor_N = 1.0;
  double huber_k = 1.345;                // noise scales (95 % efficiency at Gaussian noise)
  double tukey_c = 4.685;                // noise scales (95 % efficiency; zero weight beyond)
  double outlier_sigma = 4.0;            // a sample is reported as an outlier beyond this many noise scales
  // ... of at least this force (N): a residual under outlier_sigma x 0.5 N (2 N) is no
  // outlier whatever the noise scale. 0.5 N is a humanoid wrist sensor's noise (the
  // family's); a log cleaner than that (a simulated trace: its MAD a few hundredths of a
  // newton) shows its contact transients beyond 4 of its own scales in 10-16 % of its
  // samples while its estimates hold within 2.4 sigma, and beyond 2 N in at most 2.1 %.
  double outlier_floor_N = 0.5;
  // The fit's residual scale (MAD) against the wrist sensors' noise (the tare's samples; at
  // least outlier_floor_N): above this ratio what the fit gives is withheld. Measured on the
  // robot-like family: calm logs 1.1-2.8 (the palms' compliance and the pose fit's error
  // add to the sensor's noise), chattering ones whose limit cycle sets the noise scale
  // itself 10-24 (one of them, within the outlier share, 4.35 sigma off on a first moment).
  double max_residual_noise_ratio = 5.0;
  double block_s = 1.0;                  // sandwich blocks: the phases of a pivot last 1-3 s
  // Not identifiable: sigma above this share of the physical scale (nominal mass; the
  // object's largest size).
  double undetermined_share = 0.5;
  // Structured residuals: a fit that leaves more than this share of its samples beyond
  // outlier_sigma noise scales does not describe the log (a limit cycle, a hand slipping,
  // a contact transient): what it gives is withheld. Measured on the robot-like family:
  // calm logs 0-0.4 % (spikes the filter let through among them); chattering ones 6-7 %
  // (one of them 4.4 sigma off: the redescending weights drop the limit cycle's peaks on
  // one side) and 23-41 % (5-25 sigma off). Gaussian noise puts 6e-5 of the samples there.
  double max_outlier_share = 0.05;
  // A determined quantity is precise when it is precise enough to act on: 2.5 sigma within
  // the accuracy a user plans a grasp and a balance with (5 % of the mass, 15 mm
  // horizontally and 30 mm vertically for the CoM: issue 9). Coarser, it is still reported
  // with its sigma, `precise: false` and this reason (coarse is not unknown). 0 = off.
  double max_sigma_mass_share = 0.02;
  double max_sigma_com_horizontal_m = 0.006;
  double max_sigma_com_vertical_m = 0.012;
  // The CoM must lie in the object's box grown by this margin, and M > 0; the unconstrained
  // estimate further out than constraint_sigma of its sigmas is a failed check and null.
  double com_margin_m = 0.0;
  double constraint_sigma = 3.0;
  int threads = 1;
  std::string validate() const;
};

// A quantity the log determines is reported (value, std), whatever its precision;
// `precise` says whether its sigma meets the reporting limits (IdentifyOptions::max_sigma_*),
// the reason says why not. `value` is empty only for what the log cannot determine (sigma
// above half the physical scale, a null space) or what a failed check withholds.
struct ScalarEstimate {
  std::optional<double> value;  // empty when not identifiable
  double std = 0.0;
  bool identifiable = false;
  bool precise = false;
  std::string reason;
};

struct VectorEstimate {
  std::array<std::optional<double>, 3> value;
  std::array<double, 3> std{};
  std::array<bool, 3> component_identifiable{};
  std::array<bool, 3> component_precise{};
  bool identifiable = false;  // all three components
  std::string reason;
};

struct FirstMoment {
  models::Vertex vertex = models::Vertex::NearRight;
  std::size_t samples = 0;
  VectorEstimate value;  // M (c - v), object frame, kg m
};

struct ContactOffset {  // the floor reaction's offset from a geometric vertex / edge, object frame
  std::string feature;  // "near-right", "edge far-right/far-left", ...
  std::size_t samples = 0;
  Eigen::Vector3d value_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d std_m = Eigen::Vector3d::Zero();
};

struct Solution {  // one estimator's answer
  ScalarEstimate mass;
  VectorEstimate com;
  std::vector<FirstMoment> first_moments;
  std::optional<VectorEstimate> bias_right, bias_left;
  std::vector<ContactOffset> contact_offsets;
  bool diagnostic = false;  // shown beside the estimate, never one: every `identifiable` false
  // The fit's mass whether or not it is reported (the CoM needs a determined mass, not a
  // reported one); NaN when not positive. Not in summary.json: mass.value is the answer.
  double mass_fit_kg = std::numeric_limits<double>::quiet_NaN();
};

struct IdentifySummary {
  Solution robust;        // Hampel-cleaned, IRLS Huber then Tukey, honest sigma, physical constraints
  Solution closed_form;   // weighted linear least squares on the cleaned samples, no robust loss
  std::size_t samples_total = 0, samples_used = 0, samples_vertex = 0, samples_edge = 0;
  std::size_t samples_face = 0, samples_airborne = 0;  // used through a logged contact point or a force plate
  std::size_t excluded_face = 0, excluded_airborne = 0, excluded_penetrating = 0;
  std::size_t excluded_dynamic = 0;     // over max_angular_acceleration_radps2
  std::size_t excluded_transition = 0;  // contact mode changing (minimum dwell)
  std::size_t excluded_motion = 0;      // no full differentiator window (log ends, gaps)
  std::size_t excluded_spikes = 0;      // Hampel filter on the hand forces
  std::size_t excluded_unlogged_couples = 0;  // every moment row along an unlogged palm torsion (no force plate)
  std::size_t outliers = 0;
  bool floor_force_logged = false;
  bool hand_couples_logged = false;  // rh_tx..lh_tz: the palms' couples, used in the moment balance
  // Unlogged palm couples: a palm on a face exerts, besides its force at its centre of
  // pressure, a torsion about the face's normal that the log does not give; the moment rows
  // along the touching palms' normals are left out, and this says what that costs.
  struct Couples {
    std::size_t samples_left_out = 0;  // samples with a row left out (a palm touching)
    // sigma of M, c_x, c_y, c_z as reported, and as predicted from this log's information
    // with the rows left out put back (the couples logged); NaN where not determined.
    std::array<double, 4> sigma{}, sigma_if_logged{};
    std::string warning;  // empty when the couples are logged or no palm touched
    Eigen::Matrix4d info_kept = Eigen::Matrix4d::Zero(), info_full = Eigen::Matrix4d::Zero();  // of (M, h), unit noise
  } couples;
  // Where the mass or a CoM component is undetermined or coarse: what an addition to the log
  // would bring, sigma of M, c_x, c_y, c_z predicted from this log's information (NaN:
  // undetermined with it too; sigma_now NaN: not reported now).
  struct Advice {
    std::string addition;
    std::array<double, 4> sigma_now{}, sigma{};
  };
  std::vector<Advice> advice;
  bool contact_point_logged = false;  // vtx_*: moments about the logged floor contact point
  bool dynamics = true;
  using Tare = analysis::TareResult;  // analysis/tare.h: the rule margins shares
  Tare tare_right, tare_left;
  double noise_hand_force_N = 0.0;  // hand-force noise, MAD of the lever-whitened moment residuals
  double noise_force_N = 0.0;    // MAD scale of the force residuals (force plate)
  double residual_rms = 0.0;     // of the whitened moment residuals at the robust solution (N)
  // How well the model fits: the weighted chi^2 per degree of freedom (in MAD noise
  // scales; ~1 when the residuals are the sensor noise), the residuals' lag-1
  // autocorrelation and integrated autocorrelation time (samples; 1 = white).
  double chi2_per_dof = 0.0, residual_lag1_autocorrelation = 0.0, autocorrelation_time = 1.0;
  std::size_t sandwich_blocks = 0;
  double sigma_inflation = 1.0;  // reported sigma / least-squares sigma, largest over the quantities
  double sigma_small_sample_factor = 1.0;  // t_0.975(G - 1) / 1.96 for G sandwich blocks (in sigma_inflation)
  double orientation_noise_rad = 0.0;     // of the logged pose, per axis
  bool instruments = false;               // errors in variables: split-sample instruments used
  std::vector<double> singular_values;  // of the physically scaled Jacobian (sqrt of the information), descending
  int null_space_dimension = 0;        // directions determined only by the weak priors
  std::string null_space_note;
  struct Timing {  // wall seconds of each stage
    double select_s = 0, closed_form_s = 0, robust_s = 0, covariance_s = 0;
  } timing;
  int iterations = 0;
  bool converged = false;
  std::string solver_message;
  // The log's rows fitted: every one up to 100,000 rows, else one in this many. The counts
  // above but samples_total are of the fitted rows (t_s.size() of them).
  std::size_t fit_stride = 1;
  // Per fitted row (all rows of the log, in order, when fit_stride is 1).
  std::vector<double> t_s;
  std::vector<int> contact;            // ContactMode as int
  std::vector<bool> used, outlier;
  std::vector<double> residual;        // scaled residual norm at the robust solution (NaN: not used)
  std::vector<double> residual_closed_form;
  std::vector<Check> checks;
};

/// The columns a log must have (the floor force fo_* is optional).
std::vector<std::string> identify_required_columns();

/// Throws InputError for an incomplete optional column group (floor force, couples,
/// contact point); a log with too few usable samples is no input error: nothing is
/// identifiable and a check says why. NumericalError when the arithmetic fails.
IdentifySummary identify_object(const models::Trace& log, const models::Scenario& scenario,
                                const IdentifyOptions& options = {});

/// The same from a log file, read twice in blocks (the tare, then the samples) and cut into
/// segments of segment_rows rows with their windows' context: memory flat in the log's
/// length, and the figures those of identify_object on the whole log (the orientation
/// noise excepted: the segments' medians, averaged).
/// A log of more than 100,000 rows is fitted on one row in ceil(rows / 100,000)
/// (IdentifySummary::fit_stride), its motion estimated from every row. Throws InputError
/// for the file's errors (as read_trace_file), Interrupted when read.stop stops it.
IdentifySummary identify_log_file(const std::filesystem::path& path, const models::Scenario& scenario,
                                  const IdentifyOptions& options, const models::TraceReadOptions& read,
                                  std::size_t segment_rows = 16384);

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pivotal::estimation
