#include "meridian/io/number_text.hpp"

#include <algorithm>
#include <cmath>

namespace meridian::inline io {

int time_decimals(double sample_rate_hz) {
  if (!(sample_rate_hz > 0) || !std::isfinite(sample_rate_hz)) return 6;
  // 1e-3 of the interval 1/rate needs ceil(log10(rate)) + 3 decimals.
  const int d = static_cast<int>(std::ceil(std::log10(sample_rate_hz) - 1e-12)) + 3;
  return std::clamp(d, 6, 15);
}

}  // namespace meridian::inline io
