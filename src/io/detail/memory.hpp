#pragma once
// Internal to io: large column vectors backed by transparent huge pages where the kernel offers
// them on request (madvise), so that filling them costs 512 times fewer page faults.
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

namespace meridian::inline io::detail {

inline void advise_huge_pages(std::vector<double>& v) {
  if (v.capacity() * sizeof(double) < (std::size_t{8} << 20)) return;
  const auto page = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(v.data()) + page - 1) & ~(page - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(v.data() + v.capacity()) & ~(page - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// Faults in the pages of [data, data + n) on `threads` threads at once (MADV_POPULATE_WRITE, Linux
// 5.14; ignored where the kernel lacks it): the kernel zeroes fresh pages at their first touch,
// and a single thread touching a large column pays for every page alone.
inline void populate(double* data, std::size_t n, unsigned threads) {
#ifdef MADV_POPULATE_WRITE
  const auto page = static_cast<std::uintptr_t>(4096);
  const auto b = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const auto e = reinterpret_cast<std::uintptr_t>(data + n) & ~(page - 1);
  if (e <= b + (std::uintptr_t{8} << 20) || threads < 2) return;
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k)
    pool.emplace_back([=] {
      const auto from = b + ((e - b) / threads * k & ~(page - 1));
      const auto to = k + 1 == threads ? e : b + ((e - b) / threads * (k + 1) & ~(page - 1));
      ::madvise(reinterpret_cast<void*>(from), to - from, MADV_POPULATE_WRITE);
    });
  for (auto& t : pool) t.join();
#else
  (void)data, (void)n, (void)threads;
#endif
}

}  // namespace meridian::io::detail
