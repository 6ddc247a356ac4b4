#pragma once
// Internal to io: large column vectors backed by transparent huge pages where the kernel offers
// them on request (madvise), so that filling them costs 512 times fewer page faults.
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace meridian::inline io::detail {

inline void advise_huge_pages(std::vector<double>& v) {
  if (v.capacity() * sizeof(double) < (std::size_t{8} << 20)) return;
  const auto page = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(v.data()) + page - 1) & ~(page - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(v.data() + v.capacity()) & ~(page - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace meridian::io::detail
