// Peak memory of the log commands against the log's length (issue 14, acceptance 5):
// `pivotal inspect`, `margins` and `identify` on synthetic logs of the paper scenario of
// 72 k, 720 k and 7.2 M rows (a 200 Hz log of 6 min, 1 h and 10 h), each command a child
// process whose peak resident set (wait4's ru_maxrss) and wall time are measured.
//
//   bench_memory PIVOTAL [--rows 72000,720000,7200000] [--dir DIR] [--commands inspect,margins,identify] [--keep 1]
//
// The log: 36 pivot cycles of the synthetic generator (tests/synthetic.h; 0.3 N force
// noise, the centre of pressure logged), 72 001 rows, tiled in time to the longer lengths
// (each tile 10 s later than the previous one's end, the object back at its start: the
// 99 seams are a thousandth of the samples). Values are written with 9 significant
// digits, as a robot's logger would.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pivotal/models/planner.h"
#include "synthetic.h"

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// Writes `rows` rows of `tile` repeated in time.
void write_log(const std::filesystem::path& path, const pivotal::models::Trace& tile, std::size_t rows) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path.string());
  std::string line;
  for (std::size_t c = 0; c < tile.names.size(); ++c) line += (c ? "," : "") + tile.names[c];
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), f);
  const auto& t = tile.column("t");
  const int tc = tile.find("t");
  const double period = t.back() - t.front() + 10.0;
  char buf[64];
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t k = r / tile.rows(), i = r % tile.rows();
    line.clear();
    for (std::size_t c = 0; c < tile.names.size(); ++c) {
      if (c) line += ',';
      double v = tile.columns[c][i];
      if (static_cast<int>(c) == tc) v += static_cast<double>(k) * period;
      const int n = std::snprintf(buf, sizeof buf, static_cast<int>(c) == tc ? "%.12g" : "%.9g", v);
      line.append(buf, static_cast<std::size_t>(n));
    }
    line += '\n';
    std::fwrite(line.data(), 1, line.size(), f);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path.string());
}

struct Measured {
  int exit_code = -1;
  double peak_MB = 0.0, wall_s = 0.0;
};

Measured run(const std::vector<std::string>& argv) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  int status = 0;
  rusage ru{};
  ::wait4(pid, &status, 0, &ru);
  Measured m;
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  m.peak_MB = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_memory PIVOTAL [--rows 72000,720000,7200000] [--dir DIR] [--commands inspect,margins,identify]\n");
    return 2;
  }
  const std::string pivotal = std::filesystem::absolute(argv[1]).string();
  std::vector<std::size_t> rows = {72000, 720000, 7200000};
  std::vector<std::string> commands = {"inspect", "margins", "identify"};
  bool keep = false;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pivotal-bench-memory-" + std::to_string(::getpid()));
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--rows") {
      rows.clear();
      for (const auto& r : split(argv[i + 1])) rows.push_back(std::stoull(r));
    } else if (a == "--dir") {
      dir = argv[i + 1];
    } else if (a == "--commands") {
      commands = split(argv[i + 1]);
    } else if (a == "--keep") {
      keep = std::string(argv[i + 1]) == "1";
    } else {
      std::fprintf(stderr, "bench_memory: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::filesystem::create_directories(dir);
  pivotal::models::Scenario sc = pivotal::models::paper_scenario();
  sc.pivot.cycles = 36;
  const pivotal::models::Trace tile =
      pivotal::testing::synthetic_trace(sc, pivotal::models::plan_pivot(sc), {.force_noise_N = 0.3, .zmp = true});
  std::printf("log: paper scenario, %zu-row tile of 36 cycles, %zu columns; peak resident memory (MB) and wall time (s)\n",
              tile.rows(), tile.names.size());
  std::printf("%-9s %10s %9s %10s %8s %5s\n", "command", "rows", "file_MB", "peak_MB", "wall_s", "exit");
  std::map<std::string, std::vector<double>> peaks;
  for (const std::size_t n : rows) {
    const auto log = dir / ("log_" + std::to_string(n) + ".csv");
    write_log(log, tile, n);
    const double file_MB = static_cast<double>(std::filesystem::file_size(log)) / 1e6;
    for (const auto& c : commands) {
      std::vector<std::string> a = {pivotal, c, log.string()};
      if (c != "inspect") a.insert(a.end(), {"--out", (dir / ("out_" + c)).string()});
      const Measured m = run(a);
      peaks[c].push_back(m.peak_MB);
      std::printf("%-9s %10zu %9.0f %10.1f %8.2f %5d\n", c.c_str(), n, file_MB, m.peak_MB, m.wall_s, m.exit_code);
      std::fflush(stdout);
    }
    if (!keep) std::filesystem::remove(log);
  }
  std::printf("peak memory, largest log over smallest:");
  for (const auto& c : commands) {
    const auto& p = peaks[c];
    std::printf(" %s %.2fx", c.c_str(), p.back() / p.front());
  }
  std::printf("\n");
  if (!keep) std::filesystem::remove_all(dir);
  return 0;
}
