// The scenario loader on arbitrary bytes: refused with an InputError, or a scenario whose
// numbers are finite and within the bounds the loader states (scenario.cpp).
#include <cstdint>
#include <string_view>

#include "invariant.h"
#include "pivotal/models/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  only_input_errors([&] {
    // base_dir: a directory with no robot descriptions, so a relative model path is refused.
    const pivotal::models::Scenario sc = pivotal::models::parse_scenario(text, "fuzz.yaml", "/nonexistent");
    PIVOTAL_FUZZ_REQUIRE(sc.object.mass_kg > 0 && std::isfinite(sc.object.mass_kg));
    for (int k = 0; k < 3; ++k) PIVOTAL_FUZZ_REQUIRE(sc.object.size_m[k] > 0 && std::isfinite(sc.object.size_m[k]));
    PIVOTAL_FUZZ_REQUIRE(sc.robot.mass_kg > 0 && std::isfinite(sc.robot.mass_kg));
    PIVOTAL_FUZZ_REQUIRE(sc.floor.friction >= 0 && std::isfinite(sc.floor.friction));
    PIVOTAL_FUZZ_REQUIRE(sc.control.period_s >= 1e-4 && sc.control.period_s <= 0.1);
  });
  return 0;
}
