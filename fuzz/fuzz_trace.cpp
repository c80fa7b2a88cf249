// The trace reader on arbitrary bytes: refused with an InputError, or a trace whose
// columns are equally long, its time column strictly increasing and its values finite.
#include <cstdint>
#include <string_view>

#include "invariant.h"
#include "pivotal/models/trace.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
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
