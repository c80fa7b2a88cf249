// The commands behind `pivotal` (SPEC.md). Each returns the exit status; bad input
// is thrown as InputError and turned into exit 2 by the caller, which then commits the
// set with summary.json alone saying what was wrong.
#pragma once

#include <string>
#include <vector>

#include "pivotal/models/output_set.h"
#include "pivotal/models/scenario.h"

namespace pivotal::app {

enum Exit : int { kOk = 0, kCheckFailed = 1, kBadInput = 2, kNumericalFailure = 3, kOutputError = 4 };

// Each command that writes files writes them into `out` and commits it (output_set.h).

int plan_command(const std::string& scenario, const models::ScenarioLimits& limits, OutputSet& out);
int simulate_command(const std::string& scenario, const models::ScenarioLimits& limits, OutputSet& out);
int run_command(const std::string& scenario, const models::ScenarioLimits& limits, OutputSet& out);
int margins_command(const std::string& trace, const std::string& scenario, OutputSet& out);
int identify_command(const std::string& log, const std::string& scenario, const std::string& mass_prior, bool hand_bias,
                     double max_angular_acceleration_radps2, bool dynamics, const std::string& precision, OutputSet& out);
int validate_command(const std::string& trace, const std::string& reference, const std::string& scenario,
                     OutputSet& out);
int inspect_command(const std::string& trace, const std::vector<std::string>& require);

}  // namespace pivotal::app
