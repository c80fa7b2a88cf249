#include "pivotal/models/output_set.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include "pivotal/models/error.h"
#include "pivotal/models/io.h"

namespace pivotal {

namespace fs = std::filesystem;

OutputError::OutputError(fs::path path, const std::string& why)
    : std::runtime_error("cannot write " + path.string() + ": " + why), path_(std::move(path)), why_(why) {}

void kill_point() {
  static const long target = [] {
    const char* v = std::getenv("PIVOTAL_TEST_KILL_POINT");
    return v ? std::strtol(v, nullptr, 10) : 0L;
  }();
  static std::atomic<long> count{0};
  if (target > 0 && ++count == target) ::raise(SIGKILL);
}

namespace {

const char* kStagingSuffix = ".tmp";

// ".<name>.pivotal-<pid>.tmp" beside the directory, or ".pivotal-<pid>.tmp" inside it.
std::string staging_name(const std::string& prefix) {
  return prefix + ".pivotal-" + std::to_string(static_cast<long>(::getpid())) + kStagingSuffix;
}

// Removes the staging directories `prefix`.pivotal-PID.tmp in `where` whose process is gone.
void remove_stale(const fs::path& where, const std::string& prefix) {
  std::error_code ec;
  fs::directory_iterator it(where, ec), end;
  const std::string head = prefix + ".pivotal-";
  for (; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() <= head.size() + 4 || n.compare(0, head.size(), head) != 0 || n.compare(n.size() - 4, 4, kStagingSuffix) != 0)
      continue;
    const std::string pid_text = n.substr(head.size(), n.size() - head.size() - 4);
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;  // alive: not ours to touch
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

void fsync_dir(const fs::path& d) {
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// True when `inner` is `outer` or inside it (both made absolute and normal).
bool is_within(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(inner, ec), b = fs::weakly_canonical(outer, ec);
  auto ia = a.begin(), ib = b.begin();
  for (; ib != b.end(); ++ia, ++ib)
    if (ia == a.end() || *ia != *ib) return false;
  return true;
}

}  // namespace

OutputSet::OutputSet(fs::path dir, std::vector<std::string> names) : dir_(std::move(dir)), names_(std::move(names)) {
  if (std::find(names_.begin(), names_.end(), "summary.json") == names_.end()) names_.push_back("summary.json");
}

OutputSet::~OutputSet() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

fs::path OutputSet::shown(const fs::path& p) const {
  if (staging_.empty()) return p;
  const fs::path rel = p.lexically_relative(staging_);
  if (rel.empty() || *rel.begin() == "..") return p;
  // write_file_atomic's own temporary (".NAME.tmp.PID") is shown as NAME.
  std::string n = rel.filename().string();
  if (n.size() > 1 && n[0] == '.') {
    const auto k = n.find(".tmp.");
    if (k != std::string::npos) n = n.substr(1, k - 1);
  }
  return dir_ / rel.parent_path() / n;
}

void OutputSet::stage() {
  if (!staging_.empty()) return;
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError(dir_.string(), 0, 0, "exists and is not a directory (expected an output directory)");
  const fs::path abs = fs::absolute(dir_, ec).lexically_normal();
  fs::path name = abs.filename();
  if (name.empty()) name = abs.parent_path().filename();  // "out/" names "out"
  const fs::path parent = abs.has_filename() ? abs.parent_path() : abs.parent_path().parent_path();
  const fs::path cwd = fs::current_path(ec);
  // A sibling is made where the parent can be written and the directory is not where this
  // process (and so, most likely, its shell) stands.
  in_place_ = name.empty() || parent.empty() || name == "." || name == ".." || (!ec && is_within(cwd, abs));
  if (!in_place_) {
    fs::create_directories(parent, ec);
    if (ec) throw OutputError(dir_, "cannot create the output directory: " + ec.message());
    in_place_ = ::access(parent.c_str(), W_OK) != 0;
  }
  if (in_place_) {
    fs::create_directories(dir_, ec);
    if (ec) throw OutputError(dir_, "cannot create the output directory: " + ec.message());
    remove_stale(dir_, "");
    staging_ = dir_ / staging_name("");
  } else {
    remove_stale(parent, "." + name.string());
    staging_ = parent / staging_name("." + name.string());
  }
  fs::remove_all(staging_, ec);
  if (::mkdir(staging_.c_str(), 0777) != 0) {
    const std::string why = std::strerror(errno);
    staging_.clear();
    throw OutputError(dir_, why);
  }
}

fs::path OutputSet::file(const std::string& name) {
  stage();
  return staging_ / name;
}

void OutputSet::discard_files() {
  if (staging_.empty()) return;
  std::error_code ec;
  for (fs::directory_iterator it(staging_, ec), end; !ec && it != end; it.increment(ec)) fs::remove_all(it->path(), ec);
}

void OutputSet::commit(std::string_view summary_json) {
  stage();
  try {
    write_file_atomic(staging_ / "summary.json", summary_json);
  } catch (const OutputError& e) {
    throw OutputError(dir_ / "summary.json", e.why());
  }
  fsync_dir(staging_);
  kill_point();
  std::error_code ec;
  if (in_place_) return commit_in_place();
  const fs::path parent = staging_.parent_path();
  if (!fs::exists(dir_, ec)) {
    if (::rename(staging_.c_str(), dir_.c_str()) == 0) {
      fsync_dir(parent);
      committed_ = true;
      how_ = "renamed";
      return;
    }
    if (errno != EEXIST && errno != ENOTEMPTY) throw OutputError(dir_, std::strerror(errno));
  }
  // The entries of dir_ that are not this command's are carried into the new set.
  bool only_files = true;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (std::find(names_.begin(), names_.end(), n) != names_.end()) continue;
    std::error_code lec;
    const auto st = it->symlink_status(lec);
    if (lec || !(fs::is_regular_file(st) || fs::is_symlink(st))) {
      only_files = false;
      break;
    }
    fs::create_hard_link(it->path(), staging_ / n, lec);
    if (lec) {
      only_files = false;
      break;
    }
  }
  if (ec || !only_files) return commit_in_place();
  kill_point();
  struct stat st{};
  if (::stat(dir_.c_str(), &st) == 0) ::chmod(staging_.c_str(), st.st_mode & 07777);
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) return commit_in_place();
  committed_ = true;
  how_ = "exchanged";
  fsync_dir(parent);
  kill_point();
  fs::remove_all(staging_, ec);  // the previous set
  kill_point();
}

// The fallback: file by file, summary.json removed first and renamed last. The carried
// hard links (if any) are dropped; the staged files are this command's alone.
void OutputSet::commit_in_place() {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw OutputError(dir_, "cannot create the output directory: " + ec.message());
  std::vector<std::string> staged;
  for (fs::directory_iterator it(staging_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (std::find(names_.begin(), names_.end(), n) != names_.end()) staged.push_back(n);
  }
  fs::remove(dir_ / "summary.json", ec);
  kill_point();
  for (const std::string& n : names_) {
    if (n == "summary.json") continue;
    const bool ours = std::find(staged.begin(), staged.end(), n) != staged.end();
    if (ours) {
      if (::rename((staging_ / n).c_str(), (dir_ / n).c_str()) != 0) throw OutputError(dir_ / n, std::strerror(errno));
    } else {
      fs::remove(dir_ / n, ec);
    }
    kill_point();
  }
  fsync_dir(dir_);
  if (::rename((staging_ / "summary.json").c_str(), (dir_ / "summary.json").c_str()) != 0)
    throw OutputError(dir_ / "summary.json", std::strerror(errno));
  fsync_dir(dir_);
  committed_ = true;
  how_ = "in place";
  fs::remove_all(staging_, ec);
  kill_point();
}

}  // namespace pivotal
