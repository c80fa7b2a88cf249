#include "pivotal/models/memory.h"

#include <cstdint>
#include <sys/mman.h>
#include <unistd.h>

#include <limits>

namespace pivotal::models {

void advise_huge_pages(const void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  if (bytes < 4 * kHuge) return;
  const auto b = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (b + kHuge - 1) & ~(kHuge - 1), hi = (b + bytes) & ~(kHuge - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

double simulation_tick_budget() {
  const double have = physical_memory_bytes();
  if (have <= 0.0) return std::numeric_limits<double>::infinity();
  return (0.5 * have - kSimulationBaseBytes) / kSimulationBytesPerTick;
}

}  // namespace pivotal::models
