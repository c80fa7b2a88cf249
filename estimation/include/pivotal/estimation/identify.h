// Identification of the object's mass and centre of mass from force logs.
//
// Model: quasi-static equilibrium of the object on its floor contact. About a contact
// vertex v the moment balance is linear in theta = (M, h = M c) (and the hand-sensor
// biases b_R, b_L, when estimated; constant in the world frame):
//     sum_i (p_i - v) x (f_i - b_i) + (R (h - M v_O)) x g = 0,
// in which gravity's cross product sees only the horizontal part of R m_v, with
// m_v = M (c - v_O) the object's first moment about v (object frame). On an edge only
// the component along the edge line holds. A force plate adds the force balance
// f_o + sum_i (f_i - b_i) + M g = 0. Face-contact samples are never used.
//
// What a log determines: about one vertex, the direction (dM = 1, dh = v_O) leaves m_v
// unchanged, so only m_v is identifiable, not M and c apart; a second pivot vertex
// gives M through m_1 - m_2 = M (v_2 - v_1); a force plate gives M through the vertical
// force balance; a prior on M gives it directly. Identifiability is decided numerically
// from the null space of the Jacobian (SVD), quantity by quantity.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pivotal/analysis/contact.h"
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
  bool estimate_hand_bias = false;       // constant world-frame bias per hand force sensor
  analysis::ContactOptions contact;      // which samples are single-vertex / edge contact
  // Quasi-static samples only: above this angular acceleration of the object (rad/s^2,
  // central differences of the logged pose) a sample is left out, since the balance has
  // no inertial term. 0: every sample (a noisy pose makes the differences useless).
  double max_angular_acceleration_radps2 = 0.0;
  double gravity_mps2 = kStandardGravity_mps2;
  std::size_t min_samples = 50;          // fewer usable samples: bad input
  double huber_k = 1.345;                // in units of the noise scale (95 % efficiency at Gaussian noise)
  double outlier_sigma = 4.0;            // a sample is reported as an outlier beyond this many noise scales
  // A quantity is identifiable when its gradient has (relatively) less than this in the
  // Jacobian's null space; null directions are those with sigma_i / sigma_max < 1e-6.
  double null_space_tolerance = 1e-6;
  int threads = 1;
  std::string validate() const;
};

struct ScalarEstimate {
  std::optional<double> value;  // empty when not identifiable
  double std = 0.0;
  bool identifiable = false;
  std::string reason;
};

struct VectorEstimate {
  std::array<std::optional<double>, 3> value;
  std::array<double, 3> std{};
  std::array<bool, 3> component_identifiable{};
  bool identifiable = false;  // all three components
  std::string reason;
};

struct FirstMoment {
  models::Vertex vertex = models::Vertex::NearRight;
  std::size_t samples = 0;
  VectorEstimate value;  // M (c - v), object frame, kg m
};

struct Solution {  // one estimator's answer
  ScalarEstimate mass;
  VectorEstimate com;
  std::vector<FirstMoment> first_moments;
  std::optional<VectorEstimate> bias_right, bias_left;
};

struct IdentifySummary {
  Solution robust;        // Ceres, robust loss, ceres::Covariance
  Solution closed_form;   // weighted linear least squares (Eigen), no robust loss
  std::size_t samples_total = 0, samples_used = 0, samples_vertex = 0, samples_edge = 0;
  std::size_t excluded_face = 0, excluded_airborne = 0, excluded_penetrating = 0;
  std::size_t excluded_dynamic = 0;  // over max_angular_acceleration_radps2
  std::size_t outliers = 0;
  bool floor_force_logged = false;
  bool hand_couples_logged = false;  // rh_tx..lh_tz: the palms' couples, used in the moment balance
  bool contact_point_logged = false;  // vtx_*: moments on a vertex about the logged floor contact point
  double noise_hand_force_N = 0.0;  // hand-force noise, MAD of the lever-whitened moment residuals
  double noise_force_N = 0.0;    // MAD scale of the force residuals (force plate)
  double residual_rms = 0.0;     // of the whitened moment residuals at the robust solution (N)
  std::vector<double> singular_values;  // of the column-scaled Jacobian, descending
  int null_space_dimension = 0;
  std::string null_space_note;
  struct Timing {  // wall seconds of each stage
    double select_s = 0, closed_form_s = 0, ceres_solve_s = 0, covariance_s = 0;
  } timing;
  int iterations = 0;
  bool converged = false;
  std::string solver_message;
  // Per sample (all samples of the log, in order).
  std::vector<double> t_s;
  std::vector<int> contact;            // ContactMode as int
  std::vector<bool> used, outlier;
  std::vector<double> residual;        // scaled residual norm at the robust solution (NaN: not used)
  std::vector<double> residual_closed_form;
  std::vector<Check> checks;
};

/// The columns a log must have (the floor force fo_* is optional).
std::vector<std::string> identify_required_columns();

/// Throws InputError when the log has too few usable samples or an incomplete floor
/// force; NumericalError when the solver fails.
IdentifySummary identify_object(const models::Trace& log, const models::Scenario& scenario,
                                const IdentifyOptions& options = {});

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pivotal::estimation
