#include "dormand_prince.h"

#include <algorithm>
#include <cmath>

namespace pivotal::sim {

namespace {
// Dormand & Prince (1980), the tableau of Hairer, Norsett & Wanner, Solving ODEs I, II.5.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176, a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// The fifth-order solution's weights are a7*; the error is theirs minus the embedded
// fourth-order solution's.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;
// Step-size control: safety factor and the largest shrink and growth of one step.
constexpr double kSafety = 0.9, kShrinkMin = 0.2, kGrowMax = 10.0;
}  // namespace

DormandPrince::DormandPrince(std::size_t n, Rhs rhs, DormandPrinceOptions options)
    : n_(n), rhs_(std::move(rhs)), o_(std::move(options)), h_(o_.first_step_s), ytmp_(n), ynew_(n) {
  for (auto& k : k_) k.resize(n);
  if (o_.absolute_tolerances.size() != n) o_.absolute_tolerances.assign(n, o_.relative_tolerance);
}

bool DormandPrince::advance(double t_end, std::vector<double>& y) {
  const double eps = 1e-12 * std::max(1.0, std::abs(t_end));
  rhs_(t_, y.data(), k_[0].data());
  ++stats_.rhs_evaluations;
  long steps = 0;
  while (t_ < t_end - eps) {
    if (++steps > o_.max_steps) {
      message_ = "more than " + std::to_string(o_.max_steps) + " steps in one control period";
      return false;
    }
    // The rest of the period in equal steps no longer than h_ (not full steps and a
    // sliver: a sliver costs as much as a step and a cut-short step's error says little).
    const double left = t_end - t_;
    const double n = std::max(1.0, std::ceil(left / h_ - 1e-9));
    const bool last = n == 1.0;
    const double h = last ? left : left / n;
    const auto stage = [&](double c, std::initializer_list<std::pair<int, double>> a, int into) {
      for (std::size_t i = 0; i < n_; ++i) {
        double s = 0.0;
        for (const auto& [k, w] : a) s += w * k_[k][i];
        ytmp_[i] = y[i] + h * s;
      }
      rhs_(t_ + c * h, ytmp_.data(), k_[into].data());
    };
    stage(c2, {{0, a21}}, 1);
    stage(c3, {{0, a31}, {1, a32}}, 2);
    stage(c4, {{0, a41}, {1, a42}, {2, a43}}, 3);
    stage(c5, {{0, a51}, {1, a52}, {2, a53}, {3, a54}}, 4);
    stage(1.0, {{0, a61}, {1, a62}, {2, a63}, {3, a64}, {4, a65}}, 5);
    for (std::size_t i = 0; i < n_; ++i)
      ynew_[i] = y[i] + h * (a71 * k_[0][i] + a73 * k_[2][i] + a74 * k_[3][i] + a75 * k_[4][i] + a76 * k_[5][i]);
    rhs_(t_ + h, ynew_.data(), k_[6].data());
    stats_.rhs_evaluations += 6;
    double err2 = 0.0;
    bool finite = true;
    for (std::size_t i = 0; i < n_; ++i) {
      const double e = h * (e1 * k_[0][i] + e3 * k_[2][i] + e4 * k_[3][i] + e5 * k_[4][i] + e6 * k_[5][i] + e7 * k_[6][i]);
      const double sc = o_.absolute_tolerances[i] + o_.relative_tolerance * std::max(std::abs(y[i]), std::abs(ynew_[i]));
      err2 += (e / sc) * (e / sc);
      finite = finite && std::isfinite(ynew_[i]) && std::isfinite(k_[6][i]);
    }
    // A non-finite trial (the step went too far) is rejected as a large error.
    const double err = finite ? std::sqrt(err2 / static_cast<double>(n_)) : 1e10;
    const double fac = err > 0.0 ? kSafety * std::pow(err, -0.2) : kGrowMax;
    if (err <= 1.0) {
      t_ = last ? t_end : t_ + h;
      y.swap(ynew_);
      for (int q : o_.quaternions) {
        const double norm = std::sqrt(y[q] * y[q] + y[q + 1] * y[q + 1] + y[q + 2] * y[q + 2] + y[q + 3] * y[q + 3]);
        for (int k = 0; k < 4; ++k) y[q + k] /= norm;
      }
      k_[0].swap(k_[6]);  // first same as last
      ++stats_.steps;
      h_ = h * std::clamp(fac, kShrinkMin, kGrowMax);
    } else {
      ++stats_.rejected;
      h_ = h * std::clamp(fac, kShrinkMin, 1.0);
      if (h_ < 1e-14 * std::max(1.0, std::abs(t_))) {
        message_ = std::string(finite ? "the step size" : "the step size, shrunk after non-finite trials,") +
                   " fell below 1e-14 s at t = " + std::to_string(t_) + " s";
        return false;
      }
    }
  }
  t_ = t_end;
  return true;
}

}  // namespace pivotal::sim
