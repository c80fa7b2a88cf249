// The Hampel filter's statistics over a sliding window, exactly: the median and the
// median absolute deviation are order statistics of the values in the window, so keeping
// the window sorted gives the very elements std::nth_element selects (not an
// approximation), at O(window) per step instead of two selections over a copy.
// Private to the estimation library (tests include it by path).
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <vector>

namespace pivotal::estimation::detail {

class SlidingMedian {
 public:
  explicit SlidingMedian(std::size_t capacity = 0) { v_.reserve(capacity); }
  void clear() { v_.clear(); }
  std::size_t size() const { return v_.size(); }
  void insert(double x) { v_.insert(std::upper_bound(v_.begin(), v_.end(), x), x); }
  // Removes one element equal to x, which must be in the window.
  void erase(double x) {
    const auto it = std::lower_bound(v_.begin(), v_.end(), x);
    assert(it != v_.end() && *it == x);
    v_.erase(it);
  }
  // The element of rank size/2 (0-based): the upper median, as nth_element at size/2 picks.
  double median() const { return v_.empty() ? 0.0 : v_[v_.size() / 2]; }
  // The element of rank size/2 of |v - med| over the window: the deviations of the values
  // at and below the median, walking down, and of those above it, walking up, are two
  // non-decreasing runs (rounding is monotone); merge them up to that rank.
  double median_abs_deviation(double med) const {
    if (v_.empty()) return 0.0;
    const std::size_t m = v_.size() / 2;
    // The median's own position; med is v_[m] when it comes from median().
    std::ptrdiff_t down = static_cast<std::ptrdiff_t>(m);
    std::size_t up = m + 1;
    double d = 0.0;
    for (std::size_t r = 0; r <= m; ++r) {
      const bool has_down = down >= 0, has_up = up < v_.size();
      const double dd = has_down ? std::abs(v_[static_cast<std::size_t>(down)] - med) : 0.0;
      const double du = has_up ? std::abs(v_[up] - med) : 0.0;
      if (has_down && (!has_up || dd <= du)) {
        d = dd;
        --down;
      } else {
        d = du;
        ++up;
      }
    }
    return d;
  }

 private:
  std::vector<double> v_;
};

}  // namespace pivotal::estimation::detail
