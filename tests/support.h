// Test helpers: a scratch directory per test, files written into it, and the
// `pivotal` executable run as a user would (exit status, stdout, stderr).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pivotal::testing {

/// A fresh directory under the system temp dir, removed at destruction.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  /// Non-empty lines of stderr.
  std::vector<std::string> err_lines() const;
};

/// The built `pivotal`.
std::string pivotal_executable();
/// Runs the built `pivotal` with these arguments (each passed as one word).
RunResult run_pivotal(const std::vector<std::string>& args);

std::string read_file(const std::filesystem::path& p);

/// `pivotal simulate paper`, run once: under ctest by the PaperSimulation fixture (its
/// directory in $PIVOTAL_PAPER_SIMULATION, tests/paper_simulation.cmake), else by the first
/// test of the binary that asks. Its output directory (summary.json, trace.csv, report.html)
/// and what it printed; the tests that read the paper's simulation share it, none writes
/// into it.
struct SharedRun {
  std::filesystem::path dir;
  RunResult result;
};
const SharedRun& paper_simulation();

/// What is wrong with the output directory of a command that failed with `exit_code`
/// and printed `err` (SPEC.md: summary.json alone, "passed": false, "exit_code", and
/// "error", the message of stderr's one line); empty when nothing is.
std::string failed_set_problem(const std::filesystem::path& dir, int exit_code, const std::string& err);

/// A GoogleTest parameter name from a label: letters and digits kept, the rest '_'.
std::string test_name(const std::string& label);
std::string source_path(const std::string& relative);

}  // namespace pivotal::testing
