// Stability and friction margins over a trace or hardware log: the static balancing
// point against the support polygon, the object's statics, and friction at the floor
// contact and at both hands. Works on any trace; needs no simulator.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pivotal/analysis/statics.h"
#include "pivotal/analysis/tare.h"
#include "pivotal/analysis/support.h"
#include "pivotal/models/check.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::analysis {

// Friction verdicts. A contact force on its friction cone (margin mu f_n - |f_t| = 0) is
// a sliding contact; a sticking one is strictly inside. The verdict is "at the cone for a
// while", not "the margin dipped below 0": a simulated sliding contact sits at the cone to
// rounding (-9e-16 N), a real one within the sensor's noise.
struct FrictionOptions {
  // A grip is judged once its normal force reaches this: 20 % of the paper's 25 N grip and
  // 10 times the ~0.5 N wrist-sensor noise of a real robot (the cone's direction is then
  // known to ~0.1 rad). Below it the hand is still closing on its face and slides into
  // place (the simulated hands do, up to ~2 N with the tangential force within 1 N of the
  // cone up to ~4 N); below ~2 N the direction of the force is noise.
  double min_grip_normal_N = 5.0;
  // The floor contact is judged from 2 N: the hands carry the box in the paper's steps 4-6
  // and the floor's normal force falls to 1-6 N while the pivot vertex slides there, so a
  // higher threshold would hide that slide; 2 N is 4 times the 0.5 N noise (+-14 degrees
  // in the force's direction), and the floor's normal is known exactly (the floor is flat).
  double min_floor_normal_N = 2.0;
  // A force outside its cone by more than the tolerance is no friction contact's (a hand
  // pulling, slipping at a weak grip, a wrong mu) at any normal force, once the force is
  // measured: |f| >= this (4 times the 0.5 N noise).
  double min_measured_force_N = 2.0;
  // "At the cone": margin <= max(tolerance, share x mu f_n). The absolute part covers
  // 0.5 N of noise per force component, which puts ~0.65-0.7 N of noise on the margin
  // (sqrt(1 + mu^2) x 0.5 N): 1 N keeps ~93 % of a sliding contact's samples at the cone,
  // so a slide stays one interval, while a sticking grip 1.7 N inside (the paper run's
  // closest, 93 % of the cone) reads at the cone for a sample in six. The share covers the
  // force sensors' gain error (1-2 % of the reading) and the simulated bristle friction,
  // which saturates within 0.5 % of the cone.
  double at_cone_tolerance_N = 1.0;
  double at_cone_share = 0.02;
  // Only runs at the cone lasting at least this long count: a noise crossing is one sample
  // (5 ms at the paper's 200 Hz), and a slide at the paper run's 6 cm/s moves the contact
  // ~1 mm in 20 ms, the simulate command's slip limit.
  double min_duration_s = 0.02;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct MarginsOptions {
  StaticsOptions statics;
  FrictionOptions friction;
  // The robot CoM's acceleration for the dynamic balancing point: a local quadratic over
  // +-50 ms (motion.h, point_acceleration: 97 % of a 2 Hz sway's acceleration); the rate of
  // its angular momentum and the hand forces come from the same fit, so that every term of
  // the balance has one bandwidth.
  double com_acceleration_half_window_s = 0.05;
  // The object's equilibrium (eqs. 2-3) is judged by the median over the samples of the
  // residual as a share of what it balances: |eq. 2| / (M g) where the floor's reaction is
  // logged; where the pose is and the object stands on a vertex or an edge, |eq. 3 about
  // the contact| / the weight's moment about it (the moment the hands must balance; its
  // lever taken as at least min_equilibrium_lever_m, so that a CoM right above the contact
  // does not divide by zero). Both shares are 1 when nothing but the weight acts. The
  // median, because a dynamic log is out of static balance by M a during short transients
  // (the paper trace: eq. 2's median 0.4 % of M g, its 95th percentile 9 %, its maximum 45 %
  // at the grasp's impact; eq. 3's median 12 %, the palms' torques and the compliant
  // floor's spread contact being outside the point model). 50 %: forces that hold the
  // object miss by their sensors' bias and noise and by what the point model leaves out
  // (a 3 N bias on each wrist of a 3 kg box is 20 % of eq. 2), forces that cannot hold it
  // leave more than half of the weight or of its moment unbalanced at most samples.
  double max_median_equilibrium_share = 0.5;
  double min_equilibrium_lever_m = 0.01;
  // ... and window by window: a stretch of equilibrium_window_s in which more than
  // max_window_unbalanced_share of the samples leave over max_median_equilibrium_share
  // unbalanced is one the logged forces cannot hold (hand forces lost for a while, a
  // sensor that stopped), whatever the median. 0.5 s is longer than any transient of the
  // paper run (the grasp's impact: 45 % of M g for a few samples) and shorter than a step.
  double equilibrium_window_s = 0.5;
  double max_window_unbalanced_share = 0.8;
  // The window counts the samples where the object is inclined at least this much (a pivot
  // inclines it 5 deg in the paper's sequence; 2 deg is four times a motion-capture pose's
  // 0.5 deg of noise, which would otherwise tilt a box resting on its face onto a vertex).
  double equilibrium_window_min_tilt_deg = 2.0;
  // The wrist sensors' offsets, tared where a hand touches nothing (analysis/tare.h, the
  // rule identify uses; here from the clear samples seen so far, so that the approach tares
  // the grasp). A hand is in contact once its tared force reaches contact_on_sigmas times
  // the tare's noise (at least friction.min_measured_force_N) and until it falls below half
  // that: only then is its friction judged. 6 sigma: a free hand's |f| (three components of
  // noise) crosses it once in 10^7 samples.
  TareOptions tare;
  double contact_on_sigmas = 6.0;
  // A limit cycle at the control rate (sim/src/ik.h: the IK's flip; any loop whose gain
  // outruns its delay) shows first in the hand forces: the 95th percentile, over the
  // samples where a hand presses (f_n >= friction.min_grip_normal_N) and the one before
  // it too, of the largest change of a component of its force from one sample to the next.
  // 3 N: the paper run's is 0.2 N (200 Hz), a wrist sensor's white noise of sigma per
  // component adds 2.77 sigma (the 95th percentile of a difference of two readings:
  // 1.4 N at the 0.5 N of a robot's wrist sensor); the chattering runs measured 8-95 N.
  double max_hand_force_ripple_N = 3.0;
  // Where a centre of pressure is logged: the 99th percentile of the distance from the
  // dynamic balancing point (the hand forces' balance with the CoM's acceleration) to it.
  // 20 mm: on the paper run the two stay within 2.6 mm (1.1 mm rms) over the sequence; a
  // foot sensor's CoP is good to a few millimetres; where the hand forces chattered the
  // point jumped 80-200 mm from the CoP in isolated samples while the CoP stayed inside.
  double max_balancing_point_cop_disagreement_m = 0.02;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

enum class Support { None, Left, Right, Double };
std::string_view to_string(Support s);

/// The margins at one sample (one row of MarginsSeries). NaN where a quantity does not
/// exist there.
struct MarginsSample {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t row = 0;  // the sample's row in the trace
  double t_s = kNaN;
  Eigen::Vector2d p_s = Eigen::Vector2d::Constant(kNaN), p_s_printed = Eigen::Vector2d::Constant(kNaN),
                  p_dyn = Eigen::Vector2d::Constant(kNaN), com_xy = Eigen::Vector2d::Constant(kNaN),
                  cop = Eigen::Vector2d::Constant(kNaN);
  double margin_m = kNaN;
  int nearest_edge = -1;
  Support support = Support::None;
  // The support polygon's extent along the world x (its back and front), NaN without one:
  // what the paper's Fig. 10 draws p_s against.
  double support_back_x_m = kNaN, support_front_x_m = kNaN;
  double widened_margin_m = kNaN;
  std::array<double, 2> grip_margin_N{kNaN, kNaN}, grip_normal_N{kNaN, kNaN}, grip_force_N{kNaN, kNaN};
  double floor_margin_N = kNaN, floor_normal_N = kNaN, floor_force_N = kNaN;
  Eigen::Vector3d f_floor_N = Eigen::Vector3d::Constant(kNaN);
  ContactMode contact = ContactMode::Airborne;
  double moment_residual_Nm = kNaN, force_residual_N = kNaN, printed_eq3_residual_Nm = kNaN, tipping_margin_m = kNaN;
};

/// One entry per sample. NaN where a quantity does not exist at that sample.
struct MarginsSeries {
  std::vector<double> t_s;
  std::vector<Eigen::Vector2d> p_s;          // static balancing point (derived form)
  std::vector<Eigen::Vector2d> p_s_printed;  // the paper's eqs. (4)-(5) as printed
  std::vector<Eigen::Vector2d> p_dyn;        // dynamic balancing point: p_s with the CoM's acceleration (balance.h)
  std::vector<Eigen::Vector2d> com_xy;       // robot CoM on the floor
  std::vector<double> margin_m;              // p_s to the support polygon's boundary, + inside
  std::vector<int> nearest_edge;
  std::vector<Support> support;
  std::vector<double> support_back_x_m, support_front_x_m;  // the support polygon's extent along x
  std::vector<double> widened_margin_m;      // combined CoM to the hull of soles + object contact
  std::vector<Eigen::Vector2d> cop;          // measured centre of pressure (zmp_*), if logged
  std::array<std::vector<double>, 2> grip_margin_N, grip_normal_N, grip_force_N;  // right, left; |f| last
  std::vector<double> floor_margin_N, floor_normal_N, floor_force_N;
  std::vector<Eigen::Vector3d> f_floor_N;    // floor reaction on the object: logged, or implied by eq. (2)
  std::vector<ContactMode> contact;          // Airborne for every sample when the pose is not logged
  std::vector<double> moment_residual_Nm, force_residual_N, printed_eq3_residual_Nm, tipping_margin_m;
  std::vector<std::size_t> row;              // each entry's row in the trace (a thinned series skips rows)

  std::size_t size() const { return t_s.size(); }
  void push(const MarginsSample& s);
  MarginsSample at(std::size_t i) const;
};

struct Extremum {
  double value = std::numeric_limits<double>::quiet_NaN();
  double t_s = std::numeric_limits<double>::quiet_NaN();
  std::size_t index = 0;
  std::optional<double> first_negative_t_s;
  std::size_t first_negative_index = 0;
  bool valid() const { return !std::isnan(value); }
};

/// A run of consecutive samples at (or outside) a friction cone: rows first..last.
struct ConeInterval {
  std::size_t first = 0, last = 0;
  double t_first_s = 0.0, t_last_s = 0.0;
  double duration_s() const { return t_last_s - t_first_s; }
};

/// One contact's friction verdict over a trace.
struct FrictionVerdict {
  double mu = 0.0, min_normal_N = 0.0;
  std::size_t margin_samples = 0;   // samples with a margin at all (contact exists, normal known)
  std::size_t judged_samples = 0;   // f_n >= min_normal_N
  std::vector<ConeInterval> intervals;  // runs at or outside the cone lasting >= min_duration_s
  std::size_t at_cone_samples = 0;  // in those intervals
  std::size_t outside_samples = 0;  // of those, outside the cone by more than the tolerance
  double at_cone_s = 0.0;           // total duration of the intervals
  Extremum judged_margin;           // least margin where f_n >= min_normal_N
  std::optional<ConeInterval> longest() const;
};

/// The verdict from per-sample series (t, margin mu f_n - |f_t|, f_n, |f|; NaN margin:
/// no contact there). A sample is at the cone when f_n >= min_normal_N and margin <=
/// max(tolerance, share mu f_n), or when |f| >= min_measured_force_N and margin < -that.
FrictionVerdict friction_verdict(const std::vector<double>& t_s, const std::vector<double>& margin_N,
                                 const std::vector<double>& normal_N, const std::vector<double>& force_N, double mu,
                                 double min_normal_N, const FrictionOptions& options);

/// The same verdict built sample by sample (row i, in order): friction_verdict is this.
class FrictionVerdictBuilder {
 public:
  FrictionVerdictBuilder(double mu, double min_normal_N, const FrictionOptions& options);
  void add(std::size_t i, double t_s, double margin_N, double normal_N, double force_N);
  FrictionVerdict finish();

 private:
  void close();
  FrictionOptions o_;
  FrictionVerdict v_;
  std::optional<ConeInterval> run_;
  std::size_t run_outside_ = 0;
};

struct MarginsSummary {
  MarginsSeries series;
  bool has_pose = false, has_floor_force = false, has_zmp = false;
  bool has_angular_momentum = false;  // com_Lx, com_Ly, com_Lz: the dynamic point includes its rate
  std::size_t samples = 0;
  std::size_t samples_outside = 0;          // margin < 0, or no balancing point, or no support
  std::size_t samples_without_support = 0;
  std::size_t samples_lifting_feet = 0;     // hand forces would lift the robot: no p_s
  std::optional<double> first_without_support_t_s;
  std::size_t first_without_support_index = 0;
  Extremum margin, widened_margin, grip_right, grip_left, floor_friction;  // least margins over every sample
  FrictionVerdict grip_right_cone, grip_left_cone, floor_cone;            // what the friction checks decide on
  FrictionOptions friction_options;                                       // the rule they were judged by
  double max_force_residual_N = std::numeric_limits<double>::quiet_NaN();
  double max_moment_residual_Nm = std::numeric_limits<double>::quiet_NaN();
  double max_printed_eq3_residual_Nm = std::numeric_limits<double>::quiet_NaN();
  // The equilibrium check's figures (MarginsOptions::max_median_equilibrium_share): the
  // median residual share of eq. 2 and of eq. 3 over the samples where each is defined
  // (NaN where none is: no floor force logged, no pose or never on a vertex or edge).
  double median_force_residual_share = std::numeric_limits<double>::quiet_NaN();
  double median_moment_residual_share = std::numeric_limits<double>::quiet_NaN();
  std::size_t force_residual_samples = 0, moment_residual_samples = 0;
  std::string equilibrium_not_judged;  // why there is no equilibrium check; empty when there is one
  // The worst window of MarginsOptions::equilibrium_window_s: the share of its samples
  // left over max_median_equilibrium_share unbalanced, and when (NaN: no window judged).
  double worst_window_unbalanced_share = std::numeric_limits<double>::quiet_NaN();
  double worst_window_t0_s = std::numeric_limits<double>::quiet_NaN(), worst_window_t1_s = std::numeric_limits<double>::quiet_NaN();
  // The tare each hand's forces had at the end of the log (analysis/tare.h), and the
  // contact threshold it gave (N).
  std::array<TareResult, 2> tare{};
  std::array<double, 2> contact_on_N{};
  double max_printed_ps_difference_m = 0.0;  // |p_s(printed) - p_s(derived)|
  double t_max_printed_ps_difference_s = 0.0;
  double max_ps_minus_cop_m = std::numeric_limits<double>::quiet_NaN();
  double rms_ps_minus_cop_m = std::numeric_limits<double>::quiet_NaN();
  double max_pdyn_minus_cop_m = std::numeric_limits<double>::quiet_NaN();  // the dynamic one, where the CoM's acceleration is known
  double rms_pdyn_minus_cop_m = std::numeric_limits<double>::quiet_NaN();
  double p99_pdyn_minus_cop_m = std::numeric_limits<double>::quiet_NaN();   // what the disagreement check judges
  std::size_t pdyn_cop_samples = 0;
  // The hand-force ripple (MarginsOptions::max_hand_force_ripple_N), right then left: the
  // 95th percentile and the largest of the per-sample change, over `pairs` pairs of
  // samples, the largest at t_max_s (row row_max); NaN where no pair was judged.
  struct Ripple {
    double p95_N = std::numeric_limits<double>::quiet_NaN();
    double max_N = std::numeric_limits<double>::quiet_NaN();
    double t_max_s = std::numeric_limits<double>::quiet_NaN();
    std::size_t row_max = 0, pairs = 0;
  };
  std::array<Ripple, 2> ripple;
  std::optional<MarginsSample> worst;  // the sample of the least margin (margin.index)
  Polygon worst_polygon;           // the support polygon at the minimum margin
  Polygon worst_widened_polygon;   // soles + object contact at that instant
  std::vector<Check> checks;
};

/// The columns a trace must have for the margins (pose, floor force and zmp are optional).
std::vector<std::string> margins_required_columns();

/// Throws InputError for values a reader cannot judge alone (contact flags other than
/// 0 or 1, an incomplete optional column group), naming the line. The summary's series
/// holds every sample.
MarginsSummary compute_margins(const models::Trace& trace, const models::Scenario& scenario,
                               const MarginsOptions& options = {});

/// The margins of a trace fed in blocks (models::scan_trace_file), with memory flat in the
/// trace's length: a sample is computed once the rows of its +-com_acceleration_half_window_s
/// window are in, handed to the sink with its row's raw values (in the header's order),
/// and dropped. finish() gives the summary, its series empty (the sink keeps what it
/// needs). The equilibrium check's medians come from a histogram (0.1 % bins, exact where
/// a bin's values are equal). compute_margins is this stream with a sink keeping every
/// sample.
class MarginsStream {
 public:
  using Sink = std::function<void(const MarginsSample& sample, const double* raw_row)>;
  /// `names`: the trace's header; `source`: its file (messages name its lines), or empty.
  MarginsStream(const models::Scenario& scenario, const MarginsOptions& options, std::vector<std::string> names,
                std::string source, Sink sink = {});
  ~MarginsStream();
  MarginsStream(const MarginsStream&) = delete;
  MarginsStream& operator=(const MarginsStream&) = delete;
  /// The next rows, in order (a block's Trace::first_row must follow the previous block's).
  void add(const models::Trace& block);
  /// Computes the samples still waiting for their window and the checks.
  MarginsSummary finish();
  /// Which optional column groups the header has (fixed at construction).
  bool has_pose() const;
  bool has_zmp() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A median from a histogram with bins 0.1 % wide over [1e-9, 1e3) (below: one bin,
/// above: one bin), each bin keeping its least and greatest value: within 0.1 % of the
/// exact median, exact where the middle values' bin holds equal values. For non-negative
/// shares (the equilibrium check) in bounded memory.
class ShareMedian {
 public:
  ShareMedian();
  void add(double v);  // v >= 0
  std::size_t count() const { return n_; }
  double median() const;  // NaN when empty
  /// The q-quantile (0 <= q <= 1), linear between the order statistics around q (n - 1);
  /// NaN when empty. For any non-negative values in that range, not only shares.
  double quantile(double q) const;

 private:
  double order_statistic(std::size_t k) const;
  std::vector<std::uint64_t> count_;
  std::vector<double> lo_, hi_;
  std::size_t n_ = 0;
};

}  // namespace pivotal::analysis
