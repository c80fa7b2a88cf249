// Trace CSV parsing throughput (MB/s) on a synthetic log shaped like a real one: the
// SPEC.md columns plus 30 joint angles, at 1 kHz. Baselines in the same run: a bare
// scan for line ends (the floor any parser pays) and a stream-extraction parser
// (what an hour-long log must not be read with).
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>
#include <sstream>

#include "pivotal/models/trace.h"

namespace {

std::string synthetic_log(int rows) {
  std::vector<std::string> names = {"t"};
  for (const auto* g : {&pivotal::models::kObjectPoseColumns, &pivotal::models::kHandPointColumns,
                        &pivotal::models::kHandForceColumns, &pivotal::models::kRobotComColumns,
                        &pivotal::models::kFootColumns})
    names.insert(names.end(), g->begin(), g->end());
  for (int j = 0; j < 30; ++j) names.push_back("q" + std::to_string(j));
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? "," : "") + names[i];
  text += '\n';
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  char buf[32];
  for (int r = 0; r < rows; ++r) {
    text += std::to_string(r * 0.001);
    for (std::size_t c = 1; c < names.size(); ++c) {
      double v = n(rng);
      if (names[c] == "obj_qw") v = 1.0;
      else if (names[c] == "obj_qx" || names[c] == "obj_qy" || names[c] == "obj_qz") v = 0.0;
      std::snprintf(buf, sizeof buf, ",%.9g", v);
      text += buf;
    }
    text += '\n';
  }
  return text;
}

const std::string& log_text() {
  static const std::string text = synthetic_log(20000);  // 20 s at 1 kHz, ~10 MB
  return text;
}

void BM_ParseTrace(benchmark::State& state) {
  const std::string& text = log_text();
  pivotal::models::TraceReadOptions opt;
  opt.required = pivotal::models::kObjectPoseColumns;
  for (auto _ : state) {
    auto tr = pivotal::models::parse_trace(text, "bench.csv", opt);
    benchmark::DoNotOptimize(tr.columns.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ParseTrace)->Unit(benchmark::kMillisecond);

// A header of N columns and two rows (issue 14: 100,000 columns took 10 s, a quadratic
// duplicate check): the time per column stays flat from 1,000 to 100,000.
void BM_WideHeader(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::string text = "t";
  for (int c = 1; c < n; ++c) text += ",c" + std::to_string(c);
  text += '\n';
  for (int r = 0; r < 2; ++r) {
    text += std::to_string(r);
    for (int c = 1; c < n; ++c) text += ",0";
    text += '\n';
  }
  for (auto _ : state) {
    auto tr = pivotal::models::parse_trace(text, "wide.csv");
    benchmark::DoNotOptimize(tr.columns.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_WideHeader)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Baseline_ScanLines(benchmark::State& state) {
  const std::string& text = log_text();
  for (auto _ : state) {
    std::size_t lines = 0;
    for (const char* p = text.data(); (p = static_cast<const char*>(std::memchr(p, '\n', text.data() + text.size() - p)));
         ++p)
      ++lines;
    benchmark::DoNotOptimize(lines);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_Baseline_ScanLines)->Unit(benchmark::kMillisecond);

void BM_Baseline_StreamExtraction(benchmark::State& state) {
  const std::string& text = log_text();
  for (auto _ : state) {
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    std::vector<double> values;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      double v;
      char comma;
      while (ls >> v) {
        values.push_back(v);
        ls >> comma;
      }
    }
    benchmark::DoNotOptimize(values.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_Baseline_StreamExtraction)->Unit(benchmark::kMillisecond);

void BM_FormatTrace(benchmark::State& state) {
  const auto tr = pivotal::models::parse_trace(log_text(), "bench.csv");
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = pivotal::models::format_trace(tr);
    bytes = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_FormatTrace)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
