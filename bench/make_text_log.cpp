// Writes a gyro rate log as text for the ingestion benchmarks (white noise plus a random walk, in
// deg/h), as loggers commonly write them:
//   make_text_log N FILE            N rows "time_s,rate_dph" at 100 Hz, the time with two decimals
//                                   and the rate with seven significant digits (about 23 bytes a row)
//   make_text_log N FILE --rate-only N rows "rate_dph", ten significant digits (16.5 bytes a row, so
//                                   10^7 samples are 165 MB); read at a fixed rate (--sample-rate-hz)
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

int main(int argc, char** argv) {
  const bool rate_only = argc == 4 && std::strcmp(argv[3], "--rate-only") == 0;
  if (argc != 3 && !rate_only) {
    std::fprintf(stderr, "usage: make_text_log N FILE [--rate-only]\n");
    return 2;
  }
  const long n = std::atol(argv[1]);
  std::FILE* f = std::fopen(argv[2], "wb");
  if (!f) return 1;
  std::mt19937_64 g(2026);
  std::normal_distribution<double> z;
  std::string buf = rate_only ? "rate_dph\n" : "time_s,rate_dph\n";
  double walk = 0;
  char num[64];
  for (long i = 0; i < n; ++i) {
    if (!rate_only) {
      const long c = i;  // t = c / 100 s, printed with two decimals
      auto r = std::to_chars(num, num + sizeof num, c / 100);
      buf.append(num, r.ptr);
      buf += '.';
      buf += static_cast<char>('0' + (c % 100) / 10);
      buf += static_cast<char>('0' + c % 10);
      buf += ',';
    }
    walk += 1e-3 * z(g);
    const double rate = 0.01 * z(g) + 1e-3 * walk;
    auto r = std::to_chars(num, num + sizeof num, rate, std::chars_format::scientific, rate_only ? 9 : 6);
    buf.append(num, r.ptr);
    buf += '\n';
    if (buf.size() > (1u << 22)) {
      std::fwrite(buf.data(), 1, buf.size(), f);
      buf.clear();
    }
  }
  std::fwrite(buf.data(), 1, buf.size(), f);
  return std::fclose(f) == 0 ? 0 : 1;
}
