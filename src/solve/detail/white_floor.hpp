#pragma once
// The white-noise floor of a sampled channel: the median over frequency of its averaged
// periodogram (docs/alignment.md "Sigma from the data"). Sensor white noise is flat up to the
// Nyquist frequency; base motion puts its power in a part of the band (a sway or bump below ~1 Hz,
// an engine's or a vehicle's vibration in lines or a band of some Hz). The median over the bins is
// the white level as long as less than half the band is above it, which a measure at one
// frequency (the second differences weight the Nyquist end; the Allan variance the low end) cannot
// promise.
//
// Estimator (Welch 1967): segments of S samples, Hann window w, no overlap; in groups of G
// consecutive segments, the mean of |X_k|^2 / sum w^2 in each bin k = 1 .. S/2 - 1 (DC and Nyquist
// left out) and its median over the bins. For white noise of variance s^2 per sample every bin has
// mean s^2 and, averaged over G segments, the distribution s^2 chi2(nu)/nu with nu = 2G; the median
// of that is s^2 (1 - 2/(9 nu))^3 (Wilson & Hilferty 1931), which is divided out. The floor is the
// median over the groups: a bump (an impulse in rate: flat in frequency) lifts the bins of its own
// group only. With a part c of the band above the floor the median over bins reads the
// 1/(2(1 - c)) quantile of the clean bins: for c = 0.36 and nu = 32 that is 1.13 s (conservative).
// Memory: one value per channel and group; one real FFT (Eigen's FFT module, kissfft) of S
// samples per S samples of a channel.
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <vector>

namespace meridian::inline solve::detail {

template <int Channels>
class WhiteFloor {
 public:
  static constexpr int kSegment = 256;

  /// group_segments: segments averaged before the median over bins (>= 4).
  explicit WhiteFloor(int group_segments) : group_(std::max(4, group_segments)) {
    window_.resize(kSegment);
    double sw2 = 0;
    for (int i = 0; i < kSegment; ++i) {
      const double s = std::sin(M_PI * (i + 0.5) / kSegment);  // Hann: sin^2, symmetric about the middle
      window_[i] = s * s;
      sw2 += window_[i] * window_[i];
    }
    norm_ = 1.0 / sw2;
    in_.resize(kSegment);
    out_.resize(kSegment / 2 + 1);
    out_.resize(kSegment);
    for (auto& c : buffer_) c.resize(kSegment);
    for (auto& p : power_) p.assign(kSegment / 2 + 1, 0.0);
  }

  /// One sample of every channel.
  void add(const std::array<double, Channels>& x) {
    for (int c = 0; c < Channels; ++c) buffer_[c][fill_] = x[c];
    if (++fill_ < kSegment) return;
    fill_ = 0;
    ++segments_;
    ++in_group_;
    for (int c = 0; c < Channels; ++c) {
      double mean = 0;
      for (double v : buffer_[c]) mean += v;
      mean /= kSegment;
      for (int i = 0; i < kSegment; ++i) in_[i] = (buffer_[c][i] - mean) * window_[i];
      fft_.fwd(out_, in_);
      for (int k = 1; k < kSegment / 2; ++k) power_[c][k] += std::norm(out_[k]);
    }
    if (in_group_ == group_) close_group();
  }

  /// Segments averaged so far.
  long segments() const { return segments_; }
  /// The white variance per sample of channel c: the median over the groups (the group in progress
  /// counts when it has half a group's segments, or when it is the only one); 0 before 4 segments.
  double variance(int c) const {
    std::vector<double> g;
    g.reserve(groups_.size() + 1);
    for (const auto& v : groups_) g.push_back(v[c]);
    if (in_group_ >= 4 && (2 * in_group_ >= group_ || groups_.empty())) g.push_back(group_floor(c));
    if (g.empty()) return 0.0;
    std::sort(g.begin(), g.end());
    const std::size_t m = g.size() / 2;
    return g.size() % 2 ? g[m] : 0.5 * (g[m - 1] + g[m]);
  }

 private:
  // The median over the bins of the group in progress, corrected to the mean (see above).
  double group_floor(int c) const {
    std::vector<double> p(power_[c].begin() + 1, power_[c].begin() + kSegment / 2);
    const auto mid = p.begin() + static_cast<std::ptrdiff_t>(p.size() / 2);  // 127 bins: the middle one
    std::nth_element(p.begin(), mid, p.end());
    const double nu = 2.0 * double(in_group_);
    return *mid * norm_ / double(in_group_) / std::pow(1.0 - 2.0 / (9.0 * nu), 3);
  }
  void close_group() {
    std::array<double, Channels> v{};
    for (int c = 0; c < Channels; ++c) v[c] = group_floor(c);
    groups_.push_back(v);
    for (auto& p : power_) std::fill(p.begin(), p.end(), 0.0);
    in_group_ = 0;
  }

  Eigen::FFT<double> fft_;
  std::vector<double> window_, in_;
  std::vector<std::complex<double>> out_;
  std::array<std::vector<double>, Channels> buffer_, power_;
  std::vector<std::array<double, Channels>> groups_;
  double norm_ = 1.0;
  int group_ = 16, fill_ = 0, in_group_ = 0;
  long segments_ = 0;
};

}  // namespace meridian::inline solve::detail
