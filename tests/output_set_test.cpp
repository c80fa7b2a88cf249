// Issue 14, failure 7 and acceptance 2: the files of one command form a set. Killing
// `margins` and `simulate` at every step of the commit (PIVOTAL_TEST_KILL_POINT, SIGKILL
// between the renames) and at random moments leaves the previous complete set or the new
// one, never a mix and never a temporary in the output directory; a staging directory a
// SIGKILL left beside it is removed by the next command. SIGINT and SIGTERM stop the
// simulation at the next control tick and write what was computed, "interrupted": true,
// exit 130 and 143.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "pivotal/models/output_set.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/trace.h"
#include "support.h"
#include "synthetic.h"

extern char** environ;

namespace pivotal {
namespace {

namespace fs = std::filesystem;

// The number of kill points of one commit (output_set.cpp): exchanging an existing
// directory 4 (staged, linked, exchanged, old set removed); in place with two files
// besides summary.json 5 (staged, summary removed, each file, done).
constexpr int kExchangeKillPoints = 4;
constexpr int kInPlaceKillPoints = 5;

struct Child {
  pid_t pid = -1;
  fs::path err;
};

Child spawn(const std::vector<std::string>& args, const fs::path& io, int kill_point = 0) {
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("PIVOTAL_TEST_KILL_POINT=", 0) != 0) env_s.emplace_back(*e);
  if (kill_point > 0) env_s.push_back("PIVOTAL_TEST_KILL_POINT=" + std::to_string(kill_point));
  std::vector<char*> env, argv;
  for (auto& e : env_s) env.push_back(e.data());
  env.push_back(nullptr);
  std::string exe = testing::pivotal_executable();
  std::vector<std::string> args_s = args;
  argv.push_back(exe.data());
  for (auto& a : args_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  Child c;
  c.err = io / "err.txt";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (posix_spawn(&c.pid, exe.c_str(), &fa, nullptr, argv.data(), env.data()) != 0) c.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return c;
}

// 128 + the signal for a process a signal ended, as a shell reports it.
int wait_exit(const Child& c) {
  int status = 0;
  if (::waitpid(c.pid, &status, 0) != c.pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> m;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    m[it->path().filename().string()] = fs::is_regular_file(it->path()) ? testing::read_file(it->path()) : "<dir>";
  return m;
}

void copy_set(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from))
    if (fs::is_regular_file(e.path())) fs::copy_file(e.path(), to / e.path().filename());
}

// Which of two complete sets a directory holds: "old", "new", or what is wrong. A set is
// named by the input its summary.json records (`key`); its CSV (deterministic for an
// input) must be that run's byte for byte, and its report must carry the same input.
std::string which_set(const fs::path& dir, const std::string& key, const std::string& csv,
                      const std::map<std::string, std::string>& old_set, const std::map<std::string, std::string>& new_set,
                      const std::string& old_input, const std::string& new_input) {
  const auto f = files_of(dir);
  for (const auto& [n, _] : f)
    if (n[0] == '.') return "a temporary " + n + " in the output directory";
  if (!f.count("summary.json")) return "no summary.json";
  const auto s = nlohmann::json::parse(f.at("summary.json"), nullptr, false);
  if (s.is_discarded()) return "summary.json is not JSON";
  const std::string in = s["inputs"].value(key, std::string());
  const bool is_old = in == old_input, is_new = in == new_input;
  if (!is_old && !is_new) return "summary.json of neither run: " + in;
  const auto& want = is_old ? old_set : new_set;
  if (f.size() != want.size()) return std::string(is_old ? "old" : "new") + " set with " + std::to_string(f.size()) + " files";
  if (f.at(csv) != want.at(csv)) return csv + " of the other run beside " + (is_old ? "the old" : "the new") + " summary.json";
  if (f.at("report.html").find(in) == std::string::npos) return "report.html of the other run";
  for (const auto& [n, content] : want)
    if (n != "summary.json" && n != "report.html" && n != csv && f.at(n) != content) return n + " changed";
  return is_old ? "old" : "new";
}

// Staging directories beside `dir` (".NAME.pivotal-PID.tmp").
std::vector<std::string> staging_beside(const fs::path& dir) {
  std::vector<std::string> v;
  const std::string head = "." + dir.filename().string() + ".pivotal-";
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    if (e.path().filename().string().rfind(head, 0) == 0) v.push_back(e.path().filename().string());
  return v;
}

TEST(OutputSet, KillingMarginsAtAnyMomentLeavesTheOldSetOrTheNew) {
  testing::ScratchDir d;
  const std::string ref = testing::source_path("tests/data/paper_reference_trace.csv");
  // A second input: the same trace with its first sample dropped (other margins.csv).
  std::string text = testing::read_file(ref);
  const auto first_eol = text.find('\n'), second_eol = text.find('\n', first_eol + 1);
  text.erase(first_eol + 1, second_eol - first_eol);
  const auto other = d.write("other.csv", text);
  const auto old_dir = d.path() / "old", new_dir = d.path() / "new";
  ASSERT_EQ(testing::run_pivotal({"margins", ref, "--out", old_dir.string()}).exit_code, 0);
  ASSERT_EQ(testing::run_pivotal({"margins", other.string(), "--out", new_dir.string()}).exit_code, 0);
  d.write("old/notes.txt", "a user's file, kept by every set\n");
  d.write("new/notes.txt", "a user's file, kept by every set\n");
  const auto old_set = files_of(old_dir), new_set = files_of(new_dir);
  ASSERT_EQ(old_set.size(), 4u);
  const auto out = d.path() / "o";
  const auto io = d.path();
  int kill_points = 0;

  // Every step of the exchange, then past the last (the command completes).
  for (int k = 1; k <= kExchangeKillPoints + 1; ++k) {
    copy_set(old_dir, out);
    const int code = wait_exit(spawn({"margins", other.string(), "--out", out.string()}, io, k));
    EXPECT_EQ(code, k <= kExchangeKillPoints ? 128 + SIGKILL : 0) << k;
    const std::string got = which_set(out, "trace", "margins.csv", old_set, new_set, ref, other.string());
    // Up to the exchange the old set stands; from it on, the new one.
    EXPECT_EQ(got, k < 3 ? "old" : "new") << "kill point " << k;
    ++kill_points;
    // What the kill left beside it (the staging directory) goes with the next command.
    ASSERT_EQ(wait_exit(spawn({"margins", other.string(), "--out", out.string()}, io)), 0);
    EXPECT_EQ(staging_beside(out), std::vector<std::string>{}) << k;
  }
  // A directory that did not exist: none, or the complete new set.
  for (int k = 1; k <= 2; ++k) {
    fs::remove_all(out);
    const int code = wait_exit(spawn({"margins", other.string(), "--out", out.string()}, io, k));
    if (k == 1) {
      EXPECT_EQ(code, 128 + SIGKILL);
      EXPECT_FALSE(fs::exists(out));
    } else {
      EXPECT_EQ(code, 0);
      auto want = new_set;
      want.erase("notes.txt");
      EXPECT_EQ(which_set(out, "trace", "margins.csv", old_set, want, ref, other.string()), "new");
    }
    ++kill_points;
  }
  // In place (a subdirectory in the output directory: no exchange): summary.json, when
  // there is one, describes the files beside it; between the renames there is none.
  for (int k = 1; k <= kInPlaceKillPoints + 1; ++k) {
    copy_set(old_dir, out);
    fs::create_directories(out / "plots");
    const int code = wait_exit(spawn({"margins", other.string(), "--out", out.string()}, io, k));
    EXPECT_EQ(code, k <= kInPlaceKillPoints ? 128 + SIGKILL : 0) << k;
    fs::remove(out / "plots");
    const auto f = files_of(out);
    if (k == 1) {
      EXPECT_EQ(which_set(out, "trace", "margins.csv", old_set, new_set, ref, other.string()), "old");
    } else if (k <= kInPlaceKillPoints - 1) {
      EXPECT_FALSE(f.count("summary.json")) << "kill point " << k << ": a summary.json beside files it does not describe";
    } else {
      EXPECT_EQ(which_set(out, "trace", "margins.csv", old_set, new_set, ref, other.string()), "new") << k;
    }
    for (const auto& [n, _] : f) EXPECT_NE(n[0], '.') << n;
    ++kill_points;
  }
  // Random moments of the whole run (SIGKILL): old or new, nothing else.
  std::mt19937 rng(14);
  std::uniform_int_distribution<int> delay_ms(0, 400);
  for (int k = 0; k < 8; ++k) {
    copy_set(old_dir, out);
    const Child c = spawn({"margins", other.string(), "--out", out.string()}, io);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ::kill(c.pid, SIGKILL);
    wait_exit(c);
    const std::string got = which_set(out, "trace", "margins.csv", old_set, new_set, ref, other.string());
    EXPECT_TRUE(got == "old" || got == "new") << got;
    ++kill_points;
  }
  EXPECT_GE(kill_points, 20);
}

TEST(OutputSet, SimulateKilledInItsCommitOrInterruptedKeepsOneSet) {
  testing::ScratchDir d;
  const auto old_dir = d.path() / "old", new_dir = d.path() / "new", out = d.path() / "o";
  // The old set: the paper task on a floor of other friction (another trace.csv).
  const auto old_sc = d.write("old.yaml", "version: 1\nname: old\nfloor: {friction: 0.7}\n");
  const auto old_run = testing::run_pivotal({"simulate", old_sc.string(), "--out", old_dir.string()});
  ASSERT_TRUE(fs::exists(old_dir / "trace.csv")) << old_run.err;
  const auto old_set = files_of(old_dir);
  // Long enough (about 10 s of wall time to its end) to be interrupted in the middle.
  const auto long_sc = d.write("long.yaml", "version: 1\nname: long\npivot: {cycles: 3, stepping: true}\n");

  // Killed at each step of the exchange: the old set, then from the exchange on the new.
  for (int k = 1; k <= kExchangeKillPoints; ++k) {
    copy_set(old_dir, out);
    const int code = wait_exit(spawn({"simulate", "paper", "--out", out.string()}, d.path(), k));
    EXPECT_EQ(code, 128 + SIGKILL) << k;
    const auto f = files_of(out);
    ASSERT_TRUE(f.count("summary.json")) << k;
    const auto s = nlohmann::json::parse(f.at("summary.json"));
    EXPECT_EQ(s["scenario"], k < 3 ? "old" : "paper") << k;
    EXPECT_EQ(f.at("trace.csv") == old_set.at("trace.csv"), k < 3) << k;
    for (const auto& [n, _] : f) EXPECT_NE(n[0], '.') << n;
  }

  // SIGKILL in the middle of the simulation: the old set, untouched.
  copy_set(old_dir, out);
  {
    const Child c = spawn({"simulate", "paper", "--out", out.string()}, d.path());
    std::this_thread::sleep_for(std::chrono::milliseconds(600));  // of a 1.3 s run
    ::kill(c.pid, SIGKILL);
    EXPECT_EQ(wait_exit(c), 128 + SIGKILL);
    EXPECT_EQ(files_of(out), old_set);
  }

  // SIGINT and SIGTERM: stopped at the next control tick; what was computed is the new
  // set, marked interrupted; no staging directory is left.
  for (const int sig : {SIGINT, SIGTERM}) {
    copy_set(old_dir, out);
    const Child c = spawn({"simulate", long_sc.string(), "--out", out.string()}, d.path());
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    ::kill(c.pid, sig);
    EXPECT_EQ(wait_exit(c), 128 + sig);
    const std::string err = testing::read_file(c.err);
    const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
    EXPECT_NE(err.find("pivotal simulate: interrupted by " + name + " at t = "), std::string::npos) << err;
    const auto f = files_of(out);
    ASSERT_TRUE(f.count("summary.json")) << err;
    const auto s = nlohmann::json::parse(f.at("summary.json"));
    EXPECT_TRUE(s["interrupted"].get<bool>());
    EXPECT_EQ(s["exit_code"], 128 + sig);
    EXPECT_FALSE(s["passed"].get<bool>());
    EXPECT_EQ(s["scenario"], "long");
    // The trace stops where the signal came: well before the sequence's end.
    const double sim_s = s["performance"]["sim_s"].get<double>();
    EXPECT_GT(sim_s, 0.0);
    constexpr double kLongRun_s = 3 * 14.5;  // three cycles of the paper's 14.5 s simulated
    EXPECT_LT(sim_s, 0.5 * kLongRun_s);
    EXPECT_EQ(f.size(), 3u);  // summary.json, trace.csv, report.html
    EXPECT_EQ(staging_beside(out), std::vector<std::string>{});
  }
}

// A write that fails (here a file-size limit, as a full disk: EFBIG instead of ENOSPC) is
// exit 4 naming the output file, not the temporary; the previous set stands and nothing
// of ours is left behind.
// SIGINT while `margins` streams a long log: the rows read so far are analysed and
// written, marked interrupted (exit 130), and the summary says how many rows were read.
TEST(OutputSet, MarginsInterruptedWhileReadingALongLogWritesWhatItRead) {
  testing::ScratchDir d;
  const models::Scenario& sc = models::paper_scenario();
  const models::Trace tile = testing::synthetic_trace(sc, models::plan_pivot(sc), {.force_noise_N = 0.3});
  constexpr int kCopies = 150;  // 300,150 rows: seconds of reading
  const models::Trace log = testing::tiled(tile, kCopies, 1.0);
  const auto path = d.path() / "long.csv";
  models::write_trace_file(path, log);
  const auto out = d.path() / "o";
  const Child c = spawn({"margins", path.string(), "--out", out.string()}, d.path());
  // Once margins.csv is being written in the staging directory, the reading is under way.
  const auto started = std::chrono::steady_clock::now();
  bool writing = false;
  while (!writing && std::chrono::steady_clock::now() - started < std::chrono::seconds(30)) {
    std::error_code ec;
    for (fs::directory_iterator it(d.path(), ec), end; !ec && it != end; it.increment(ec))
      if (it->path().filename().string().rfind(".o.pivotal-", 0) == 0 && fs::file_size(it->path() / "margins.csv", ec) > 0 && !ec)
        writing = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(writing);
  ::kill(c.pid, SIGINT);
  EXPECT_EQ(wait_exit(c), 128 + SIGINT);
  const std::string err = testing::read_file(c.err);
  EXPECT_NE(err.find("pivotal margins: interrupted by SIGINT after "), std::string::npos) << err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  EXPECT_TRUE(s["interrupted"].get<bool>());
  EXPECT_EQ(s["exit_code"], 128 + SIGINT);
  const std::size_t rows_read = s["rows_read"].get<std::size_t>();
  EXPECT_GT(rows_read, 0u);
  EXPECT_LT(rows_read, log.rows());
  EXPECT_EQ(s["samples"].get<std::size_t>(), rows_read);
  std::ifstream csv(out / "margins.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, rows_read + 1);
  for (const auto& [n, _] : files_of(d.path())) EXPECT_NE(n.rfind(".o.pivotal-", 0), 0u) << n;  // no staging left
}

TEST(OutputSet, AWriteThatFailsIsExitFourNamingTheOutputAndKeepsTheOldSet) {
  testing::ScratchDir d;
  const std::string ref = testing::source_path("tests/data/paper_reference_trace.csv");
  const auto out = d.path() / "o";
  ASSERT_EQ(testing::run_pivotal({"margins", ref, "--out", out.string()}).exit_code, 0);
  const auto before = files_of(out);
  // 200 blocks of 512 bytes (POSIX sh): summary.json fits, margins.csv (1.2 MB) does not.
  const std::string cmd = "ulimit -f 200; trap '' XFSZ; exec '" + testing::pivotal_executable() + "' margins '" + ref +
                          "' --out '" + out.string() + "' 2> '" + (d.path() / "err.txt").string() + "'";
  const int status = std::system(("sh -c \"" + cmd + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 4);
  const std::string err = testing::read_file(d.path() / "err.txt");
  EXPECT_EQ(err, "pivotal: error: cannot write " + (out / "margins.csv").string() + ": File too large\n");
  EXPECT_EQ(files_of(out), before);
  EXPECT_EQ(staging_beside(out), std::vector<std::string>{});
}

}  // namespace
}  // namespace pivotal
