// The one windowed scan of a streamed trace (models::scan_trace_file's blocks), for every
// analysis whose sample at a row needs the rows around it (the margins' local fits of the
// CoM's acceleration, identify's pose fits, contact dwell and spike filter): the rows are
// buffered column by column, and each core of `core_rows` rows is handed on once the rows
// its windows reach are in, `context_s` seconds and `context_rows` rows on either side (the
// last core at the end of the trace with what there is). Behind the next core the buffer
// keeps what its windows reach back to, the row before that too (a run that goes on across
// a gap in the log then still starts before the core, as in the whole log), from an even
// row of the trace (split-sample fits pair even and odd rows). Memory: a core and its
// context, whatever the trace's length; the results are those on the whole trace.
#pragma once

#include <cstddef>
#include <functional>

#include "pivotal/models/trace.h"

namespace pivotal::models {

class TraceSegments {
 public:
  /// The buffer (Trace::first_row its first row's index in the trace) and the core [lo, hi)
  /// in it; rows of the buffer outside the core are its context.
  using Process = std::function<void(const Trace& buffer, std::size_t lo, std::size_t hi)>;
  TraceSegments(std::size_t core_rows, double context_s, std::size_t context_rows, Process process);
  /// The next block of the trace (its columns in the same order as the first block's).
  void add(const Trace& block);
  /// The rows not yet handed on, as the last core.
  void finish();

 private:
  std::size_t core_rows_;
  double context_s_;
  std::size_t context_rows_;
  Process process_;
  Trace buf_;
  std::size_t next_ = 0;  // the trace's first row not yet handed on
};

}  // namespace pivotal::models
