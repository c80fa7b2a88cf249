// The commands behind `pivotal` (SPEC.md). Each returns the exit status; bad input
// is thrown as InputError and turned into exit 2 by the caller.
#pragma once

#include <string>
#include <vector>

namespace pivotal::app {

enum Exit : int { kOk = 0, kCheckFailed = 1, kBadInput = 2, kNumericalFailure = 3 };

int plan_command(const std::string& scenario, const std::string& out_dir);
int simulate_command(const std::string& scenario, const std::string& out_dir);
int run_command(const std::string& scenario, const std::string& out_dir);
int margins_command(const std::string& trace, const std::string& scenario, const std::string& out_dir);
int identify_command(const std::string& log, const std::string& scenario, const std::string& mass_prior, bool hand_bias,
                     double max_angular_acceleration_radps2, bool dynamics, const std::string& out_dir);
int validate_command(const std::string& trace, const std::string& reference, const std::string& scenario,
                     const std::string& out_dir);
int inspect_command(const std::string& trace, const std::vector<std::string>& require);

}  // namespace pivotal::app
