#include "support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace pivotal::testing {

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("pivotal-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path ScratchDir::write(const std::string& name, const std::string& content) const {
  const auto p = path_ / name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string test_name(const std::string& label) {
  std::string n = label;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

std::string source_path(const std::string& relative) { return std::string(PIVOTAL_SOURCE_DIR) + "/" + relative; }

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}
}  // namespace

std::vector<std::string> RunResult::err_lines() const {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  return lines;
}

std::string failed_set_problem(const std::filesystem::path& dir, int exit_code, const std::string& err) {
  std::vector<std::string> names;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    names.push_back(it->path().filename().string());
  if (ec) return dir.string() + ": " + ec.message();
  if (names != std::vector<std::string>{"summary.json"}) {
    std::string all;
    for (const auto& n : names) all += " " + n;
    return dir.string() + " holds" + (all.empty() ? " nothing" : all) + " (expected summary.json alone)";
  }
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"), nullptr, false);
  if (s.is_discarded()) return "summary.json is not JSON";
  if (s.value("passed", true) != false) return "summary.json: passed is not false";
  if (s.value("exit_code", -1) != exit_code) return "summary.json: exit_code " + s["exit_code"].dump();
  const std::string prefix = "pivotal: error: ";
  std::string line = err.substr(0, err.find('\n'));
  if (line.rfind(prefix, 0) == 0) line = line.substr(prefix.size());
  if (s.value("error", std::string()) != line) return "summary.json: error " + s["error"].dump() + ", stderr " + line;
  return {};
}

std::string pivotal_executable() { return PIVOTAL_EXE; }

RunResult run_pivotal(const std::vector<std::string>& args) {
  ScratchDir io;
  std::string cmd = quote(PIVOTAL_EXE);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " < /dev/null > " + quote((io.path() / "out").string()) + " 2> " + quote((io.path() / "err").string());
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(io.path() / "out");
  r.err = read_file(io.path() / "err");
  return r;
}

const SharedRun& paper_simulation() {
  static const ScratchDir dir;
  static const SharedRun run = [] {
    SharedRun r;
    if (const char* fixture = std::getenv("PIVOTAL_PAPER_SIMULATION"); fixture != nullptr && *fixture != '\0') {
      const std::filesystem::path f(fixture);
      r.dir = f / "run";
      r.result.exit_code = std::stoi(read_file(f / "exit_code.txt"));
      r.result.out = read_file(f / "out.txt");
      r.result.err = read_file(f / "err.txt");
      return r;
    }
    r.dir = dir.path() / "paper-simulation";
    r.result = run_pivotal({"simulate", "paper", "--out", r.dir.string()});
    return r;
  }();
  return run;
}

}  // namespace pivotal::testing
