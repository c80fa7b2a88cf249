// The `phase` column of a simulated trace: the pivot task's phase (control::Phase) as its
// code, 0..5. One table of the names, for the controller that writes the column and the
// analyses and reports that read it.
#pragma once

#include <array>
#include <string_view>

namespace pivotal::models {

inline constexpr std::array<std::string_view, 6> kPhaseNames = {"approach", "close", "settle", "sequence", "hold", "step"};
inline constexpr int kPhaseSequenceCode = 3;
inline constexpr int kPhaseHoldCode = 4;

/// The code of a phase's name, or -1.
constexpr int phase_code(std::string_view name) {
  for (std::size_t k = 0; k < kPhaseNames.size(); ++k)
    if (kPhaseNames[k] == name) return static_cast<int>(k);
  return -1;
}

}  // namespace pivotal::models
