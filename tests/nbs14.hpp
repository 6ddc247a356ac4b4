#pragma once
// The NBS14 test data of NIST SP 1065 (Riley 2008), Sec. 12, p. 107, shared by the Allan tests
// (test_allan_nbs14.cpp, test_allan_total.cpp): the 9-point fractional-frequency set, the same as
// phase as printed, and the portable generator of the 1000-point set.
#include <cstdint>
#include <vector>

namespace meridian::test {

// SP 1065 Sec. 12, p. 107: nine fractional frequencies.
inline const std::vector<double> kNbs14Freq{892, 809, 823, 798, 671, 644, 883, 903, 677};
// The same as phase, as printed (5 decimals), tau0 = 1.
inline const std::vector<double> kNbs14Phase{0.00000,  103.11111, 123.22222, 157.33333, 166.44444,
                                             48.55555, -96.33333, -2.22222,  111.88889, 0.00000};

// SP 1065 Sec. 12, p. 107, the portable generator: n[i+1] = 16807 n[i] mod 2147483647,
// n[0] = 1234567890 (16807 n < 2^46: no overflow in 64 bits).
inline constexpr std::uint64_t kNbs14Seed = 1234567890;
inline constexpr std::uint64_t nbs14_next(std::uint64_t n) { return (16807 * n) % 2147483647; }

// The 1000-point set: y[i] = n[i] / 2147483647.
inline std::vector<double> nbs14_1000() {
  std::vector<double> y(1000);
  std::uint64_t n = kNbs14Seed;
  for (auto& v : y) {
    v = static_cast<double>(n) / 2147483647.0;
    n = nbs14_next(n);
  }
  return y;
}

}  // namespace meridian::test
