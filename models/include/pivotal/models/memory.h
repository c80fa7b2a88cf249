// Memory hints for the analyses' long per-sample arrays.
#pragma once

#include <cstddef>

namespace pivotal::models {

/// A long log's per-sample arrays are hundreds of MB, and faulting them in 4 KB pages
/// costs more than filling them (measured here: ~12 us a page, 3 ns a byte, in a VM):
/// ask for transparent huge pages on the whole 2 MB extents of a fresh buffer of `bytes`
/// at `p` before it is first written. A hint: ignored where unsupported, for buffers
/// under 8 MB, or when no huge page is free.
void advise_huge_pages(const void* p, std::size_t bytes);

// What a simulation holds per control tick (the trace's row, the recorder's signals and
// the summary's series): measured 3.0 kB (the paper run 38.6 MB for 2,900 ticks, three
// stepping cycles 74.5 MB for 15,040), taken as 4 kB, above a 64 MB base (the model, the
// libraries). Half the machine's physical memory is a run's budget.
inline constexpr double kSimulationBytesPerTick = 4096.0;
inline constexpr double kSimulationBaseBytes = 64e6;
/// The machine's physical memory in bytes (0 when unknown).
double physical_memory_bytes();
/// The memory a run of `ticks` control ticks needs, by the figures above.
inline double simulation_bytes(double ticks) { return kSimulationBaseBytes + ticks * kSimulationBytesPerTick; }
/// The most control ticks a run may take on this machine (half its memory); infinite when
/// the memory is unknown.
double simulation_tick_budget();

}  // namespace pivotal::models
