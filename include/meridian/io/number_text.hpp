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
#include <cstddef>

namespace meridian::inline io {

/// Room to reserve for one number of write_shortest or write_integer (the longest double,
/// "-2.2250738585072014e-308", has 24 characters), or of write_fixed with |v| < 1e15 and at most
/// 15 decimals.
inline constexpr std::size_t kNumberChars = 40;

/// Shortest round-trip text of v at p (at most 24 characters; "nan", "inf" for those); returns the
/// end.
inline char* write_shortest(char* p, double v) { return std::to_chars(p, p + kNumberChars, v).ptr; }

/// v with `decimals` decimals (correctly rounded, as printf %.Nf) at p; values too long for
/// kNumberChars fall back to write_shortest. Returns the end.
inline char* write_fixed(char* p, double v, int decimals) {
  const auto r = std::to_chars(p, p + kNumberChars, v, std::chars_format::fixed, decimals);
  return r.ec == std::errc() ? r.ptr : write_shortest(p, v);
}

inline char* write_integer(char* p, long long v) { return std::to_chars(p, p + kNumberChars, v).ptr; }

/// Decimals of a time stamp t = (i + 1/2 or 1) / rate that keep every stamp distinct and within
/// 1e-3 of a sample interval: 6 (microseconds, the format of every log so far) up to 1 kHz, one
/// more per decade above.
int time_decimals(double sample_rate_hz);

}  // namespace meridian::inline io
