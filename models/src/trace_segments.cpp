#include "pivotal/models/trace_segments.h"

#include <algorithm>

#include "pivotal/models/check_macros.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::models {

TraceSegments::TraceSegments(std::size_t core_rows, double context_s, std::size_t context_rows, Process process)
    : core_rows_(core_rows), context_s_(context_s), context_rows_(context_rows), process_(std::move(process)) {
  PIVOTAL_DEMAND(core_rows > 0);
}

void TraceSegments::add(const Trace& block) {
  if (buf_.names.empty()) {
    buf_.names = block.names;
    buf_.source = block.source;
    buf_.columns.assign(block.names.size(), {});
  }
  PIVOTAL_DEMAND_MSG(block.names == buf_.names && block.first_row == buf_.first_row + buf_.rows(),
                     "trace segments: blocks of one trace, in order");
  for (std::size_t c = 0; c < block.columns.size(); ++c)
    buf_.columns[c].insert(buf_.columns[c].end(), block.columns[c].begin(), block.columns[c].end());
  // Every core that is ready, then the rows behind the last one's context dropped once: a
  // block of many cores costs one shift of the buffer, not one per core.
  const auto& t = buf_.column(kTimeColumn);
  std::size_t last_hi = 0;
  while (true) {
    const std::size_t lo = next_ - buf_.first_row, hi = lo + core_rows_, n = buf_.rows();
    if (hi > n || n - hi < context_rows_) break;
    if (!(t.back() - t[hi - 1] > context_s_)) break;
    process_(buf_, lo, hi);
    next_ += core_rows_;
    last_hi = hi;
  }
  if (last_hi == 0) return;
  const std::size_t hi = last_hi;
  std::size_t keep = hi;
  while (keep > 0 && t[hi] - t[keep - 1] <= context_s_) --keep;
  if (keep > 0) --keep;
  keep = std::min(keep, hi - std::min(hi, context_rows_));
  if ((buf_.first_row + keep) % 2) --keep;
  for (auto& c : buf_.columns) c.erase(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(keep));
  buf_.first_row += keep;
}

void TraceSegments::finish() {
  if (buf_.rows() > next_ - buf_.first_row) process_(buf_, next_ - buf_.first_row, buf_.rows());
}

}  // namespace pivotal::models
