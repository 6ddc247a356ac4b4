#pragma once
// Internal to the solve module: a record (or a dwell) cut into detection windows of equal length,
// in bounded memory. Beyond kMaxWindows windows the windows are merged in pairs and their length
// doubled (detection gets coarser on very long records; the sums are unchanged). W is any
// mergeable window sum (Moments, the strapdown window) with W::merge(const W&).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace meridian::inline solve::detail {

template <class W>
class WindowAccumulator {
 public:
  static constexpr std::size_t kMaxWindows = 4096;
  /// Windows of length_s (s) from t = 0; t of at() is relative to that start.
  void start(double length_s) {
    windows_.clear();
    length_ = length_s;
    inverse_ = 1.0 / length_s;
  }
  bool started() const { return length_ > 0; }
  /// Allocates the bound at once (a record solved live: one allocation for its whole life, no
  /// regrowth); only where one accumulator serves the whole record.
  void reserve_bound() { windows_.reserve(kMaxWindows); }
  /// The window holding time t_s (s from the start; t < 0 counts as the first window).
  W& at(double t_s) {
    std::size_t i = index(t_s);
    while (i >= kMaxWindows) {  // merge neighbours in place (k / 2 <= k: no sum is read after it is overwritten)
      const std::size_t n = windows_.size();
      for (std::size_t k = 0; k < n; k += 2) {
        W w = windows_[k];
        if (k + 1 < n) w.merge(windows_[k + 1]);
        windows_[k / 2] = w;
      }
      windows_.resize((n + 1) / 2);
      length_ *= 2;
      inverse_ = 1.0 / length_;
      i = index(t_s);
    }
    if (windows_.size() <= i) windows_.resize(i + 1);
    return windows_[i];
  }
  const std::vector<W>& windows() const { return windows_; }
  /// Hands the windows over and frees the accumulator.
  std::vector<W> release() {
    std::vector<W> out;
    out.swap(windows_);
    return out;
  }

 private:
  // floor(t / length), by a multiply where that is sure to give the same: below 2^22, t * (1 / length)
  // is within 2^-30 of t / length, so more than 1e-8 from a whole number both have the same floor;
  // nearer one, divide. (The division every sample stood on the path to the window's sums.)
  std::size_t index(double t_s) const {
    const double q = t_s * inverse_;
    if (!(q > 0)) return 0;
    const double f = std::floor(q);
    if (q < 0x1p22 && q - f > 1e-8 && f + 1 - q > 1e-8) return static_cast<std::size_t>(f);
    return static_cast<std::size_t>(std::max(0.0, std::floor(t_s / length_)));
  }
  std::vector<W> windows_;
  double length_ = 0, inverse_ = 0;
};

}  // namespace meridian::inline solve::detail
