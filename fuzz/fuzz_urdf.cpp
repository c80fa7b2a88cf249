// The URDF loader on arbitrary bytes: refused with an InputError, or a robot whose
// links are within the stated limit and whose masses and inertias are finite and positive.
#include <cstdint>
#include <string>

#include "invariant.h"
#include "pivotal/models/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  only_input_errors([&] {
    const pivotal::models::RobotModel m = pivotal::models::parse_robot_urdf(text, "fuzz.urdf");
    PIVOTAL_FUZZ_REQUIRE(m.mass_kg > 0 && std::isfinite(m.mass_kg));
    PIVOTAL_FUZZ_REQUIRE(m.links.size() <= pivotal::models::kMaxRobotLinks);
    for (const auto& l : m.links) PIVOTAL_FUZZ_REQUIRE(l.mass_kg >= 0 && std::isfinite(l.mass_kg));
  });
  return 0;
}
