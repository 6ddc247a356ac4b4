#pragma once
/// \file number_text.hpp
/// Numbers as text for large outputs (sample logs, IMU records), formatted in place with
/// std::to_chars: no locale, no allocation, no iostream.
///
/// write_shortest gives the shortest decimal text that reads back (strtod, std::from_chars, Python
/// float) as the very same double (round-trip exact; Ryu, Adams 2018), e.g. 7.2921150e-05 ->
/// "7.292115e-05", so a record keeps every bit of the simulated physics in fewer bytes than %.17g.
/// write_fixed gives a fixed number of decimals (correctly rounded), for time stamps.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace meridian::inline io {

/// Room to reserve for one number of write_shortest or write_integer (the longest double,
/// "-2.2250738585072014e-308", has 24 characters), or of write_fixed with |v| < 1e15 and at most
/// 15 decimals.
inline constexpr std::size_t kNumberChars = 40;

/// Shortest round-trip text of v at p (at most 24 characters; "nan", "inf" for those); returns the
/// end.
inline char* write_shortest(char* p, double v) { return std::to_chars(p, p + kNumberChars, v).ptr; }

/// v with `decimals` decimals (correctly rounded, as printf %.Nf and std::to_chars fixed) at p;
/// values too long for kNumberChars fall back to write_shortest. Returns the end. A fast path for
/// time stamps: for 0 <= v 10^decimals < 1e12, x = v 10^decimals is within 1.2e-4 of the exact
/// product (one rounding), so away from a half-integer by more than 1e-3 its nearest integer is
/// the correctly rounded one; other values go through std::to_chars (same text, tests check).
inline char* write_fixed(char* p, double v, int decimals) {
  constexpr double kPow10[10] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  if (decimals >= 0 && decimals <= 9 && v >= 0) {
    const double x = v * kPow10[decimals];
    const double f = x - std::floor(x);
    if (x < 1e12 && std::abs(f - 0.5) > 1e-3) {
      char d[24];
      const int n = static_cast<int>(std::to_chars(d, d + 24, static_cast<unsigned long long>(x + 0.5)).ptr - d);
      if (n <= decimals) {
        *p++ = '0';
        *p++ = '.';
        for (int i = n; i < decimals; ++i) *p++ = '0';
        std::memcpy(p, d, static_cast<std::size_t>(n));
        return p + n;
      }
      const int ip = n - decimals;
      std::memcpy(p, d, static_cast<std::size_t>(ip));
      p += ip;
      if (decimals == 0) return p;
      *p++ = '.';
      std::memcpy(p, d + ip, static_cast<std::size_t>(decimals));
      return p + decimals;
    }
  }
  const auto r = std::to_chars(p, p + kNumberChars, v, std::chars_format::fixed, decimals);
  return r.ec == std::errc() ? r.ptr : write_shortest(p, v);
}

/// write_shortest with a memory of the last value: a column that repeats its value (a platform
/// at rest has one truth rate per dwell) is copied, not formatted again. Same text.
class ShortestColumn {
 public:
  char* write(char* p, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    if (len_ == 0 || bits != bits_) {
      bits_ = bits;
      len_ = static_cast<std::size_t>(write_shortest(text_, v) - text_);
    }
    std::memcpy(p, text_, len_);
    return p + len_;
  }

 private:
  std::uint64_t bits_ = 0;
  std::size_t len_ = 0;
  char text_[kNumberChars];
};

inline char* write_integer(char* p, long long v) { return std::to_chars(p, p + kNumberChars, v).ptr; }

/// Decimals of a time stamp t = (i + 1/2 or 1) / rate that keep every stamp distinct and within
/// 1e-3 of a sample interval: 6 (microseconds, the format of every log so far) up to 1 kHz, one
/// more per decade above.
int time_decimals(double sample_rate_hz);

}  // namespace meridian::inline io
