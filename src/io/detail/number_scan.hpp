#pragma once
// Internal to io: the number scanner of the two text readers that parse whole rows in place, the
// bulk column loader (column_load.cpp) and the streaming row reader's fast path (text_table.cpp).
// Both fall back to the row reader's general path (parse_finite_double, per field) for anything
// the scanner does not take, so the two accept the same text and give the same doubles.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fast_float/fast_float.h>

namespace meridian::inline io::detail {

inline bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Eight characters from p as a little-endian word (the first in the low byte).
inline std::uint64_t load8(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap64(v);
  return v;
}
// True when all eight are decimal digits: a byte b is one when neither b + 0x46 nor b - 0x30 sets
// bit 7 (a carry or borrow between bytes starts only at a byte that is not a digit).
inline bool eight_digits(std::uint64_t v) {
  return (((v + 0x4646464646464646u) | (v - 0x3030303030303030u)) & 0x8080808080808080u) == 0;
}
// Their value, combined in pairs, fours and eights: three multiplies instead of a chain of eight
// multiply-adds, which is what a long fraction ("-1.311765933e-02") otherwise waits on.
inline std::uint64_t eight_digits_value(std::uint64_t v) {
  v -= 0x3030303030303030u;
  v = (v * 10 + (v >> 8)) & 0x00FF00FF00FF00FFu;    // 16-bit lanes: 10 d0 + d1, ...
  v = (v * 100 + (v >> 16)) & 0x0000FFFF0000FFFFu;  // 32-bit lanes: four digits each
  return (v & 0xFFFFFFFFu) * 10000 + (v >> 32);
}

// A decimal number the fast path can convert exactly: up to 19 digits whose value m fits in 53
// bits and a power of ten p with |p| <= 22. Then m and 10^|p| are doubles exactly and one IEEE
// multiply or divide rounds correctly (Clinger's fast path, as in fast_float): the result is the
// correctly rounded value, the same as std::from_chars; other values of up to 19 digits go to
// Eisel-Lemire below. Anything else (more digits, inf/nan, hex) returns false. Runs of eight
// digits are converted at once (eight_digits_value) where eight bytes remain before e.
inline constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
inline bool parse_simple(const char*& p, const char* e, double& out) {
  // The sign without a branch: a random sign would be mispredicted every other number.
  const char* s = p;
  const bool neg = *s == '-';
  s += static_cast<int>(neg) | static_cast<int>(*s == '+');
  std::uint64_t m = 0;
  int digits = 0, frac = 0;
  for (std::uint64_t v; e - s >= 8 && eight_digits(v = load8(s)); s += 8, digits += 8)
    m = m * 100000000 + eight_digits_value(v);
  while (s < e && static_cast<unsigned>(*s - '0') < 10) {
    m = m * 10 + static_cast<unsigned>(*s - '0');
    ++s;
    ++digits;
  }
  if (s < e && *s == '.') {
    ++s;
    for (std::uint64_t v; e - s >= 8 && eight_digits(v = load8(s)); s += 8, digits += 8, frac += 8)
      m = m * 100000000 + eight_digits_value(v);
    while (s < e && static_cast<unsigned>(*s - '0') < 10) {
      m = m * 10 + static_cast<unsigned>(*s - '0');
      ++s;
      ++digits;
      ++frac;
    }
  }
  if (digits == 0 || digits > 19) return false;
  int exp = 0;
  if (s < e && (*s == 'e' || *s == 'E')) {
    ++s;
    bool eneg = false;
    if (s < e && (*s == '-' || *s == '+')) {
      eneg = *s == '-';
      ++s;
    }
    int ed = 0;
    while (s < e && static_cast<unsigned>(*s - '0') < 10 && ed < 4) {
      exp = exp * 10 + (*s - '0');
      ++s;
      ++ed;
    }
    if (ed == 0 || (s < e && static_cast<unsigned>(*s - '0') < 10)) return false;
    if (eneg) exp = -exp;
  }
  const int pw = exp - frac;
  if (m <= (std::uint64_t{1} << 53) && pw >= -22 && pw <= 22) {
    double v = static_cast<double>(m);
    v = pw < 0 ? v / kPow10[-pw] : v * kPow10[pw];
    out = std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) | (static_cast<std::uint64_t>(neg) << 63));
  } else {
    // The exact m * 10^pw (m < 10^19) by Eisel-Lemire, the step fast_float takes after its own
    // parse of the same digits ("-4.273608410699486e-08", pw = -23, is the usual IMU increment):
    // calling it here saves parsing them twice. Its rare undecided case (power2 < 0), an
    // underflow to zero and an overflow are left to fast_float's whole parse and the caller.
    const fast_float::adjusted_mantissa am = fast_float::compute_float<fast_float::binary_format<double>>(pw, m);
    if (am.power2 < 0) return false;
    fast_float::to_float(neg, am, out);
    if ((out == 0 && m != 0) || !std::isfinite(out)) return false;
  }
  p = s;
  return true;
}

// A finite number at p (p < e), by the fast path or else fast_float (Eisel-Lemire, Lemire 2021:
// the correctly rounded double, as std::from_chars gives); p moves past it. False for what the
// readers' general path must judge: no number, inf/nan, and a zero from fast_float (it rounds an
// underflow such as "1e-400" to 0, which the general path refuses as std::from_chars does).
inline bool scan_number(const char*& p, const char* e, double& out) {
  if (parse_simple(p, e, out)) return true;
  // fast_float, like std::from_chars, takes no '+'; the general path takes one.
  const char* q = p + (*p == '+' && e - p > 1 && p[1] != '-' && p[1] != '+');
  const auto res = fast_float::from_chars(q, e, out);
  if (res.ec != std::errc() || !std::isfinite(out) || out == 0) return false;
  p = res.ptr;
  return true;
}

}  // namespace meridian::inline io::detail
