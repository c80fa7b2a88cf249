// The one windowed scan (models/trace_segments.h) that the margins and identify stream a
// log through: every row handed on once, in order, in cores whose context (the rows within
// context_s and context_rows on either side) is in the buffer around them, the buffer
// from an even row; the same cores whatever the blocks the log comes in.
#include <gtest/gtest.h>

#include <random>

#include "pivotal/models/trace_segments.h"

namespace pivotal::models {
namespace {

// A log at 100 Hz with a 0.7 s gap after row 500 and jittered times.
Trace gapped_log(std::size_t rows) {
  Trace t;
  t.add_column("t");
  t.add_column("x");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  for (std::size_t i = 0; i < rows; ++i) {
    const double ti = 0.01 * static_cast<double>(i) + (i > 500 ? 0.7 : 0.0) + jitter(rng);
    t.append_row(std::array<double, 2>{ti, static_cast<double>(i)});
  }
  return t;
}

struct Core {
  std::size_t first, last;  // the trace's rows of the core
  bool operator==(const Core&) const = default;
};

std::vector<Core> scan(const Trace& log, std::size_t block_rows, std::size_t core_rows, double context_s, std::size_t context_rows) {
  std::vector<Core> cores;
  const auto& t = log.column("t");
  TraceSegments seg(core_rows, context_s, context_rows, [&](const Trace& b, std::size_t lo, std::size_t hi) {
    EXPECT_EQ(b.first_row % 2, 0u) << "the buffer starts at an even row";
    // Bounded memory: a block, a core not yet complete and the contexts on either side
    // (0.4 s is at most 67 rows at the log's closest spacing, 6 ms), never the whole log.
    EXPECT_LE(b.rows(), block_rows + 2 * core_rows + 2 * (67 + context_rows) + 2);
    const auto& bx = b.column("x");
    for (std::size_t p = lo; p < hi; ++p) EXPECT_EQ(bx[p], static_cast<double>(b.first_row + p));  // the trace's rows
    // The context: every row of the trace within context_s or context_rows of the core is in the buffer.
    const std::size_t first = b.first_row + lo, last = b.first_row + hi - 1;
    for (std::size_t r = 0; r < t.size(); ++r) {
      const bool needed = (r < first && (t[first] - t[r] <= context_s || first - r <= context_rows)) ||
                          (r > last && (t[r] - t[last] <= context_s || r - last <= context_rows));
      if (needed) {
        EXPECT_GE(r, b.first_row) << "row " << r << " behind the core " << first;
        EXPECT_LT(r, b.first_row + b.rows()) << "row " << r << " ahead of the core " << last;
      }
    }
    cores.push_back({first, last});
  });
  for (std::size_t r = 0; r < log.rows(); r += block_rows) seg.add(rows_of(log, r, std::min(log.rows(), r + block_rows)));
  seg.finish();
  return cores;
}

TEST(TraceSegments, EveryRowOnceInOrderWithItsContextWhateverTheBlocks) {
  const Trace log = gapped_log(1234);
  for (const auto& [core_rows, context_s, context_rows] :
       {std::tuple<std::size_t, double, std::size_t>{100, 0.05, 0}, {256, 0.4, 7}, {1, 0.02, 3}, {5000, 0.1, 0}}) {
    const std::vector<Core> whole = scan(log, log.rows(), core_rows, context_s, context_rows);
    ASSERT_FALSE(whole.empty());
    EXPECT_EQ(whole.front().first, 0u);
    EXPECT_EQ(whole.back().last, log.rows() - 1);
    for (std::size_t k = 1; k < whole.size(); ++k) EXPECT_EQ(whole[k].first, whole[k - 1].last + 1);
    for (std::size_t k = 0; k + 1 < whole.size(); ++k) EXPECT_EQ(whole[k].last - whole[k].first + 1, core_rows);
    for (std::size_t block : {1u, 7u, 333u}) EXPECT_EQ(scan(log, block, core_rows, context_s, context_rows), whole) << block;
  }
}

}  // namespace
}  // namespace pivotal::models
