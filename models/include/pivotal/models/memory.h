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

}  // namespace pivotal::models
