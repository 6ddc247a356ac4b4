// Text ingestion alone: the parallel column loader (io/column_load.hpp) reading one column of a
// log, best of three; prints JSON {bytes, rows, seconds, mb_per_s}.
//   ingest_text FILE COLUMN [THREADS]
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "meridian/io/column_load.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: ingest_text FILE COLUMN [THREADS]\n");
    return 2;
  }
  struct stat st {};
  ::stat(argv[1], &st);
  double best = 1e300;
  std::size_t rows = 0;
  bool parallel = false;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    auto src = meridian::open_log(argv[1], {});
    const std::size_t col = src->column_index(argv[2]);
    meridian::ColumnLoadOptions o;
    o.threads = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 0;
    const auto load = meridian::load_columns(*src, {&col, 1}, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows = load.rows;
    parallel = load.parallel;
    if (s < best) best = s;
  }
  std::printf("{\"bytes\": %lld, \"rows\": %zu, \"parallel\": %s, \"seconds\": %.4f, \"mb_per_s\": %.1f}\n",
              static_cast<long long>(st.st_size), rows, parallel ? "true" : "false", best,
              static_cast<double>(st.st_size) / 1e6 / best);
  return 0;
}
