#include "degrade.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace pivotal::testing {

namespace {

// A rate is the source's divided by k when period x rate is within this of a whole number:
// simulated and logged periods are exact to far better than 1 %; anything further off
// needs interpolation, which a logger does not do.
constexpr double kWholeRatioTolerance = 0.01;

// One random stream per effect, so that switching one effect leaves the others' draws.
enum Stream : std::uint32_t { kDrop = 1, kPosition, kOrientation, kForce, kCouple, kSpikes, kJitter };

std::mt19937_64 stream(std::uint64_t seed, Stream s) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(s)};
  return std::mt19937_64(seq);
}

bool is_simulator_column(std::string_view n) {
  return n.starts_with("fo_") || n.starts_with("vtx_") || n.find("_true_") != std::string_view::npos;
}

// The first `count` entries of a uniform random permutation of 0..n-1 (partial Fisher-Yates).
std::vector<std::size_t> pick_distinct(std::size_t n, std::size_t count, std::mt19937_64& rng) {
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  for (std::size_t i = 0; i < count; ++i) {
    std::uniform_int_distribution<std::size_t> pick(i, n - 1);
    std::swap(idx[i], idx[pick(rng)]);
  }
  idx.resize(count);
  return idx;
}

std::size_t rounded_count(double fraction, std::size_t n) {
  return static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
}

bool finite_nonnegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::string why_invalid(const DegradeOptions& o) {
  const auto got = [](double v) { return ", got " + std::to_string(v); };
  if (!finite_nonnegative(o.rate_hz)) return "rate_hz: expected >= 0 (0 keeps every row)" + got(o.rate_hz);
  if (!(o.drop_fraction >= 0.0 && o.drop_fraction < 1.0)) return "drop_fraction: expected in [0, 1)" + got(o.drop_fraction);
  if (!finite_nonnegative(o.position_noise_m)) return "position_noise_m: expected >= 0" + got(o.position_noise_m);
  if (!finite_nonnegative(o.orientation_noise_deg)) return "orientation_noise_deg: expected >= 0" + got(o.orientation_noise_deg);
  if (!finite_nonnegative(o.force_noise_N)) return "force_noise_N: expected >= 0" + got(o.force_noise_N);
  if (!finite_nonnegative(o.couple_noise_Nm)) return "couple_noise_Nm: expected >= 0" + got(o.couple_noise_Nm);
  if (!o.bias_right_N.allFinite() || !o.bias_left_N.allFinite()) return "bias_right_N, bias_left_N: expected finite";
  if (!finite_nonnegative(o.time_jitter_s)) return "time_jitter_s: expected >= 0" + got(o.time_jitter_s);
  const SpikeOptions& s = o.spikes;
  if (s.enabled) {
    if (!(s.fraction >= 0.0 && s.fraction <= 1.0)) return "spikes.fraction: expected in [0, 1]" + got(s.fraction);
    if (!(std::isfinite(s.min_N) && s.min_N > 0.0)) return "spikes.min_N: expected > 0" + got(s.min_N);
    if (!(std::isfinite(s.max_N) && s.max_N >= s.min_N)) return "spikes.max_N: expected >= spikes.min_N" + got(s.max_N);
    if (s.extreme && !(std::isfinite(s.extreme_N) && s.extreme_N > 0.0))
      return "spikes.extreme_N: expected finite and > 0" + got(s.extreme_N);
  }
  return {};
}

models::Trace degrade_to_hardware_log(const models::Trace& sim, const DegradeOptions& o) {
  if (const std::string why = why_invalid(o); !why.empty()) throw std::invalid_argument("degrade: " + why);
  const int t_col = sim.find("t");
  if (t_col < 0) throw std::invalid_argument("degrade: expected a column 't' in " + sim.source);
  const std::vector<double>& t_in = sim.columns[static_cast<std::size_t>(t_col)];
  const std::size_t n_in = sim.rows();
  for (std::size_t i = 1; i < n_in; ++i)
    if (!(t_in[i] > t_in[i - 1]))
      throw std::invalid_argument("degrade: expected t strictly increasing, row " + std::to_string(i) + " has " +
                                  std::to_string(t_in[i]) + " after " + std::to_string(t_in[i - 1]));

  // Decimation: every k-th row from the first.
  std::size_t k = 1;
  if (o.rate_hz > 0 && n_in >= 2) {
    std::vector<double> dt(n_in - 1);
    for (std::size_t i = 1; i < n_in; ++i) dt[i - 1] = t_in[i] - t_in[i - 1];
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    const double source_dt = dt[dt.size() / 2];  // median: robust to a logger's gaps
    const double ratio = 1.0 / (o.rate_hz * source_dt);
    const double whole = std::round(ratio);
    if (whole < 1.0 || std::abs(ratio - whole) > kWholeRatioTolerance * whole)
      throw std::invalid_argument("degrade: rate_hz: expected the source's " + std::to_string(1.0 / source_dt) +
                                  " Hz divided by a whole number, got " + std::to_string(o.rate_hz) + " Hz");
    k = static_cast<std::size_t>(whole);
  }
  std::vector<std::size_t> rows;  // source rows kept, in order
  for (std::size_t i = 0; i < n_in; i += k) rows.push_back(i);

  // Lost rows.
  {
    auto rng = stream(o.seed, kDrop);
    std::vector<bool> lost(rows.size(), false);
    for (std::size_t i : pick_distinct(rows.size(), rounded_count(o.drop_fraction, rows.size()), rng)) lost[i] = true;
    std::vector<std::size_t> kept;
    kept.reserve(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (!lost[i]) kept.push_back(rows[i]);
    rows = std::move(kept);
  }

  models::Trace out;
  out.source = sim.source;
  for (std::size_t c = 0; c < sim.names.size(); ++c) {
    if (o.drop_simulator_columns && is_simulator_column(sim.names[c])) continue;
    out.add_column(sim.names[c]);
    std::vector<double>& dst = out.columns.back();
    dst.reserve(rows.size());
    for (std::size_t r : rows) dst.push_back(sim.columns[c][r]);
  }
  const std::size_t n = out.rows();
  const auto col = [&](std::string_view name) -> std::vector<double>* {
    const int i = out.find(name);
    return i < 0 ? nullptr : &out.columns[static_cast<std::size_t>(i)];
  };

  // Object pose.
  {
    auto rng = stream(o.seed, kPosition);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (const char* name : {"obj_x", "obj_y", "obj_z"})
      if (auto* c = col(name); c && o.position_noise_m > 0)
        for (double& v : *c) v += o.position_noise_m * normal(rng);
  }
  if (auto *qw = col("obj_qw"), *qx = col("obj_qx"), *qy = col("obj_qy"), *qz = col("obj_qz");
      qw && qx && qy && qz && o.orientation_noise_deg > 0) {
    auto rng = stream(o.seed, kOrientation);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double sigma_rad = o.orientation_noise_deg * std::numbers::pi / 180.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d r_W = sigma_rad * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));  // rotation vector
      const double angle = r_W.norm();
      const Eigen::Quaterniond dq =
          angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, r_W / angle)) : Eigen::Quaterniond::Identity();
      const Eigen::Quaterniond q = (dq * Eigen::Quaterniond((*qw)[i], (*qx)[i], (*qy)[i], (*qz)[i])).normalized();
      (*qw)[i] = q.w();
      (*qx)[i] = q.x();
      (*qy)[i] = q.y();
      (*qz)[i] = q.z();
    }
  }

  // Wrist sensors: noise and bias on the forces, noise on the couples.
  {
    auto rng = stream(o.seed, kForce);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (std::size_t j = 0; j < models::kHandForceColumns.size(); ++j) {
      auto* c = col(models::kHandForceColumns[j]);
      if (!c) continue;
      const double bias = j < 3 ? o.bias_right_N[static_cast<Eigen::Index>(j)] : o.bias_left_N[static_cast<Eigen::Index>(j - 3)];
      for (double& v : *c) v += bias + (o.force_noise_N > 0 ? o.force_noise_N * normal(rng) : 0.0);
    }
  }
  {
    auto rng = stream(o.seed, kCouple);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (const char* name : {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"})
      if (auto* c = col(name); c && o.couple_noise_Nm > 0)
        for (double& v : *c) v += o.couple_noise_Nm * normal(rng);
  }

  // Spikes: whole readings replaced, one channel per row hit.
  if (o.spikes.enabled) {
    const SpikeOptions& s = o.spikes;
    std::vector<std::vector<double>*> channels;
    for (const auto& name : models::kHandForceColumns)
      if (auto* c = col(name)) channels.push_back(c);
    if (channels.empty()) throw std::invalid_argument("degrade: spikes: expected rh_f* or lh_f* columns in " + sim.source);
    const std::size_t count = rounded_count(s.fraction, n);
    const std::size_t total = count + (s.extreme ? 1 : 0);
    if (total > n)
      throw std::invalid_argument("degrade: spikes: expected at most one spike a row, got " + std::to_string(total) + " spikes for " +
                                  std::to_string(n) + " rows");
    auto rng = stream(o.seed, kSpikes);
    std::uniform_int_distribution<std::size_t> channel(0, channels.size() - 1);
    std::bernoulli_distribution negative(0.5);
    std::uniform_real_distribution<double> log_magnitude(std::log(s.min_N), std::log(s.max_N));
    const std::vector<std::size_t> hit = pick_distinct(n, total, rng);
    for (std::size_t i = 0; i < total; ++i) {
      std::vector<double>& c = *channels[channel(rng)];
      const double sign = negative(rng) ? -1.0 : 1.0;
      const double magnitude = i < count ? std::clamp(std::exp(log_magnitude(rng)), s.min_N, s.max_N) : s.extreme_N;
      c[hit[i]] = sign * magnitude;
    }
  }

  // Timestamps: below half the least spacing, the jitter cannot reorder two rows.
  if (o.time_jitter_s > 0 && n > 0) {
    std::vector<double>& t = *col("t");
    double min_spacing = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < n; ++i) min_spacing = std::min(min_spacing, t[i] - t[i - 1]);
    if (!(o.time_jitter_s < 0.5 * min_spacing))
      throw std::invalid_argument("degrade: time_jitter_s: expected below half the kept rows' least spacing (" +
                                  std::to_string(0.5 * min_spacing) + " s), got " + std::to_string(o.time_jitter_s) + " s");
    auto rng = stream(o.seed, kJitter);
    std::uniform_real_distribution<double> jitter(-o.time_jitter_s, o.time_jitter_s);
    for (double& v : t) v += jitter(rng);
  }
  return out;
}

}  // namespace pivotal::testing
