// The trace reader on arbitrary bytes: refused with an InputError, or a trace whose
// columns are equally long, its time column strictly increasing and its values finite;
// read in blocks of 3 rows (the streamed reader), the same rows or the same error.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "invariant.h"
#include "pivotal/models/trace.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // The streamed reader: its blocks joined are the whole parse, or it fails as that does.
  std::optional<pivotal::models::Trace> whole;
  std::string whole_error, streamed_error;
  try {
    whole = pivotal::models::parse_trace(text, "fuzz.csv");
  } catch (const pivotal::InputError& e) {
    whole_error = e.what();
  }
  pivotal::models::Trace joined;
  try {
    pivotal::models::scan_trace(text, "fuzz.csv", {}, [&](const pivotal::models::Trace& b) {
      PIVOTAL_FUZZ_REQUIRE(b.first_row == joined.rows() && b.rows() <= 3);
      if (joined.names.empty()) joined.names = b.names, joined.columns.assign(b.names.size(), {});
      for (std::size_t c = 0; c < b.columns.size(); ++c)
        joined.columns[c].insert(joined.columns[c].end(), b.columns[c].begin(), b.columns[c].end());
    }, 3);
  } catch (const pivotal::InputError& e) {
    streamed_error = e.what();
  }
  PIVOTAL_FUZZ_REQUIRE(streamed_error == whole_error);
  if (whole) PIVOTAL_FUZZ_REQUIRE(joined.columns == whole->columns && joined.names == whole->names);
  only_input_errors([&] {
    const pivotal::models::Trace tr = pivotal::models::parse_trace(text, "fuzz.csv");
    PIVOTAL_FUZZ_REQUIRE(tr.names.size() == tr.columns.size());
    PIVOTAL_FUZZ_REQUIRE(tr.has("t"));
    for (const auto& c : tr.columns) PIVOTAL_FUZZ_REQUIRE(c.size() == tr.rows());
    const auto& t = tr.column("t");
    for (std::size_t i = 1; i < t.size(); ++i) PIVOTAL_FUZZ_REQUIRE(t[i] > t[i - 1]);
    for (const auto& c : tr.columns)
      for (double v : c) PIVOTAL_FUZZ_REQUIRE(std::isfinite(v));
  });
  return 0;
}
