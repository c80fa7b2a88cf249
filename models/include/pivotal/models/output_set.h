// The files of one command as a set (SPEC.md): written into a staging directory beside
// the output directory, then moved into place in one step, so that a reader of the output
// directory sees either the previous complete set or the new one, never a mix, and never
// a temporary file of ours.
//
// How the step is made:
// - `--out` does not exist: the staging directory is renamed to it (rename(2)).
// - `--out` exists and holds only files: the files of it that are not this command's
//   (another command's trace.csv, a user's notes) are hard-linked into the staging
//   directory, which is then exchanged with it in one renameat2(RENAME_EXCHANGE); the old
//   directory, now at the staging name, is removed. This command's own names that the
//   new set lacks (the report of a run that failed on its input) are gone with it.
// - Otherwise (a subdirectory in it, `--out` the working directory or above it, a
//   filesystem without the exchange, a parent that cannot be written): the files are
//   renamed into it one by one, summary.json removed first and written last, so that a
//   summary.json always describes the files beside it (OutputSet::how() "in place").
// A staging directory left by a process that was killed (SIGKILL) is removed by the next
// command that writes the same output directory.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pivotal {

/// An output that could not be written (disk full, permission): exit 4. `path` is the
/// output path a user knows, never the temporary.
class OutputError : public std::runtime_error {
 public:
  OutputError(std::filesystem::path path, const std::string& why);
  const std::filesystem::path& path() const { return path_; }
  const std::string& why() const { return why_; }

 private:
  std::filesystem::path path_;
  std::string why_;
};

class OutputSet {
 public:
  /// `names`: every file the command may write into `dir`, summary.json among them.
  OutputSet(std::filesystem::path dir, std::vector<std::string> names);
  ~OutputSet();  // removes the staging directory unless committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  /// Where to write `name` (one of the names) before the commit; creates the staging
  /// directory on first use. Throws InputError when `dir` cannot be an output directory.
  std::filesystem::path file(const std::string& name);
  /// Forgets every file written so far (a failed command's set is its summary alone).
  void discard_files();
  /// Writes summary.json and moves the set into place. Throws OutputError.
  void commit(std::string_view summary_json);
  bool committed() const { return committed_; }
  /// "exchanged", "renamed" or "in place" (see above); empty before the commit.
  const std::string& how() const { return how_; }
  /// The output path a user knows for a path in the staging directory (messages).
  std::filesystem::path shown(const std::filesystem::path& p) const;

 private:
  void stage();
  void commit_in_place();
  std::filesystem::path dir_;
  std::vector<std::string> names_;
  std::filesystem::path staging_;
  bool in_place_ = false;  // staging inside dir_ (a sibling cannot be made)
  bool committed_ = false;
  std::string how_;
};

/// Fault injection for the kill-point test: when the environment variable
/// PIVOTAL_TEST_KILL_POINT is N, the N-th call in the process (counting from 1) raises
/// SIGKILL. The commit calls it between each of its steps.
void kill_point();

}  // namespace pivotal
