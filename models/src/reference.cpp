#include "pivotal/models/reference.h"

#include "pivotal/models/check_macros.h"

#include <charconv>
#include <cmath>
#include <filesystem>

#include "pivotal/models/error.h"
#include "pivotal/models/io.h"
#include "yaml_reader.h"

extern "C" const char pivotal_paper_figures_yaml[];
extern "C" const char pivotal_paper_figures_yaml_end[];

namespace pivotal::models {

namespace {

// A shift searched beyond this is a different run, not a clock offset.
constexpr double kMaxAlignmentShift_s = 60.0;

using detail::describe;
using detail::fmt;

const char* const kEvents[] = {"start", "end", "sequence_start", "sequence_end"};

struct StatisticName {
  const char* name;
  FigureStatistic statistic;
};
constexpr StatisticName kStatistics[] = {
    {"final", FigureStatistic::Final},   {"mean", FigureStatistic::Mean},
    {"min", FigureStatistic::Min},       {"max", FigureStatistic::Max},
    {"change", FigureStatistic::Change}, {"extreme_change", FigureStatistic::ExtremeChange},
    {"phase_duration", FigureStatistic::PhaseDuration}, {"band", FigureStatistic::Band}};

class ReferenceReader : public detail::YamlReader {
 public:
  ReferenceReader(std::string file, std::string base_dir) : YamlReader(std::move(file)), base_dir_(std::move(base_dir)) {}

  Reference read(const YAML::Node& root) {
    if (!root.IsMap()) fail(root, "", "expected a reference mapping with 'version: 1' and 'kind', found " + describe(root));
    auto top = keys(root, "", {"version", "kind", "name", "trace", "align", "signals", "figures"});
    if (!top.count("version")) fail(root, "version", "missing (expected 'version: 1' at the top)");
    if (integer(top["version"], "version", 1, 1000) != 1) fail(top["version"], "version", "unsupported version (expected 1)");
    if (!top.count("kind")) fail(root, "kind", "missing (expected 'kind: trace' or 'kind: figures')");
    Reference r;
    r.source = file_;
    const std::string kind = text(top["kind"], "kind");
    if (kind == "trace") r.kind = Reference::Kind::Trace;
    else if (kind == "figures") r.kind = Reference::Kind::Figures;
    else fail(top["kind"], "kind", "expected trace or figures, found '" + kind + "'");
    r.name = top.count("name") ? text(top["name"], "name") : std::filesystem::path(file_).stem().string();
    const auto only = [&](const char* key, Reference::Kind k) {
      if (top.count(key) && r.kind != k)
        fail(top[key], key, std::string("belongs to 'kind: ") + (k == Reference::Kind::Trace ? "trace" : "figures") + "'");
    };
    only("trace", Reference::Kind::Trace);
    only("align", Reference::Kind::Trace);
    only("signals", Reference::Kind::Trace);
    only("figures", Reference::Kind::Figures);
    if (r.kind == Reference::Kind::Trace) {
      if (!top.count("trace")) fail(root, "trace", "missing (expected the reference trace CSV's path)");
      std::filesystem::path p = text(top["trace"], "trace");
      if (p.is_relative()) p = std::filesystem::path(base_dir_) / p;
      r.trace_path = p;
      if (top.count("align")) {
        auto a = keys(top["align"], "align", {"signal", "max_shift_s", "enabled"});
        if (a.count("signal")) r.align_signal = text(a["signal"], "align.signal");
        if (a.count("max_shift_s")) {
          r.max_shift_s = non_negative(a["max_shift_s"], "align.max_shift_s", "time in seconds");
          if (r.max_shift_s > kMaxAlignmentShift_s)
            fail(a["max_shift_s"], "align.max_shift_s", "expected at most " + fmt(kMaxAlignmentShift_s) + " s, found " + fmt(r.max_shift_s));
        }
        if (a.count("enabled")) r.align = boolean(a["enabled"], "align.enabled");
      }
      if (top.count("signals")) {
        const YAML::Node& list = top["signals"];
        if (!list.IsSequence() || list.size() == 0) fail(list, "signals", "expected a non-empty list, found " + describe(list));
        for (std::size_t i = 0; i < list.size(); ++i) r.signals.push_back(signal(list[i], "signals[" + std::to_string(i) + "]"));
      }
    } else {
      if (!top.count("figures")) fail(root, "figures", "missing (expected a list of figures)");
      const YAML::Node& list = top["figures"];
      if (!list.IsSequence() || list.size() == 0) fail(list, "figures", "expected a non-empty list, found " + describe(list));
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string key = "figures[" + std::to_string(i) + "]";
        r.figures.push_back(figure(list[i], key));
        const std::string& id = r.figures.back().id;
        for (std::size_t j = 0; !id.empty() && j + 1 < r.figures.size(); ++j)
          if (r.figures[j].id == id) fail(list[i], key + ".id", "'" + id + "' is the id of figures[" + std::to_string(j) + "] already");
      }
    }
    return r;
  }

 private:
  SignalTolerance signal(const YAML::Node& n, const std::string& key) {
    auto k = keys(n, key, {"name", "rmse", "max_abs", "final_abs", "unit", "why"});
    SignalTolerance s;
    s.line = line_of(n);
    if (!k.count("name")) fail(n, key + ".name", "missing (expected the signal's name)");
    s.signal = text(k["name"], key + ".name");
    for (const auto& [name, to] : {std::pair<const char*, double*>{"rmse", &s.rmse}, {"max_abs", &s.max_abs}, {"final_abs", &s.final_abs}})
      if (k.count(name)) *to = non_negative(k[name], key + "." + name, "tolerance");
    if (std::isnan(s.rmse) && std::isnan(s.max_abs) && std::isnan(s.final_abs))
      fail(n, key, "expected at least one of rmse, max_abs, final_abs");
    if (k.count("unit")) s.unit = text(k["unit"], key + ".unit");
    if (!k.count("why")) fail(n, key + ".why", "missing (every tolerance gives its reason)");
    s.why = text(k["why"], key + ".why");
    return s;
  }

  TraceTime time(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) fail(n, key, "expected a time in seconds or an event (start, end, sequence_start, sequence_end, each +-seconds), found " + describe(n));
    const std::string& s = n.Scalar();
    TraceTime t;
    double v = 0.0;
    if (const auto r = std::from_chars(s.data(), s.data() + s.size(), v); r.ec == std::errc() && r.ptr == s.data() + s.size()) {
      if (!std::isfinite(v)) fail(n, key, "expected a finite time, found " + describe(n));
      t.event.clear();
      t.offset_s = v;
      return t;
    }
    for (const char* e : kEvents) {
      const std::string_view ev(e);
      if (s.compare(0, ev.size(), ev) != 0) continue;
      const std::string rest = s.substr(ev.size());
      if (rest.empty()) return {std::string(ev), 0.0};
      if (rest[0] != '+' && rest[0] != '-') continue;  // e.g. "sequence_start" is not "start..."
      const char* b = rest.data() + 1;
      const auto r = std::from_chars(b, rest.data() + rest.size(), v);
      if (r.ec != std::errc() || r.ptr != rest.data() + rest.size() || !std::isfinite(v))
        fail(n, key, "expected EVENT+SECONDS or EVENT-SECONDS, found " + describe(n));
      return {std::string(ev), rest[0] == '-' ? -v : v};
    }
    fail(n, key, "expected a time in seconds or an event (start, end, sequence_start, sequence_end, each +-seconds), found " + describe(n));
  }

  ReferenceFigure figure(const YAML::Node& n, const std::string& key) {
    auto k = keys(n, key, {"id", "name", "signal", "statistic", "window_s", "phase", "band", "expected", "tolerance", "at_most",
                           "at_least", "unit", "why", "source"});
    ReferenceFigure f;
    f.line = line_of(n);
    if (k.count("id")) {
      f.id = text(k["id"], key + ".id");
      if (f.id.empty() || f.id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        fail(k["id"], key + ".id", "expected lower-case letters, digits and '_', found '" + f.id + "'");
    }
    for (const char* req : {"name", "statistic", "why"})
      if (!k.count(req)) fail(n, key + "." + req, "missing");
    f.name = text(k["name"], key + ".name");
    const std::string st = text(k["statistic"], key + ".statistic");
    bool known = false;
    for (const auto& s : kStatistics)
      if (st == s.name) f.statistic = s.statistic, known = true;
    if (!known) fail(k["statistic"], key + ".statistic",
                     "expected final, mean, min, max, change, extreme_change, phase_duration or band, found '" + st + "'");
    if (f.statistic == FigureStatistic::PhaseDuration) {
      if (!k.count("phase")) fail(n, key + ".phase", "missing (phase_duration needs the phase's name)");
      f.phase = text(k["phase"], key + ".phase");
      if (k.count("signal")) fail(k["signal"], key + ".signal", "phase_duration takes no signal (it reads the phase column)");
    } else {
      if (!k.count("signal")) fail(n, key + ".signal", "missing (expected a trace column or derived signal)");
      f.signal = text(k["signal"], key + ".signal");
      if (k.count("phase")) fail(k["phase"], key + ".phase", "only phase_duration takes a phase");
    }
    if (k.count("window_s")) {
      const YAML::Node& w = k["window_s"];
      if (!w.IsSequence() || w.size() != 2) fail(w, key + ".window_s", "expected [from, to], found " + describe(w));
      f.from = time(w[0], key + ".window_s[0]");
      f.to = time(w[1], key + ".window_s[1]");
    }
    if (f.statistic == FigureStatistic::Band) {
      if (!k.count("band")) fail(n, key + ".band", "missing (band needs [[t_s, value], ...])");
      const YAML::Node& b = k["band"];
      if (!b.IsSequence() || b.size() < 2) fail(b, key + ".band", "expected at least two [t_s, value] points, found " + describe(b));
      for (std::size_t i = 0; i < b.size(); ++i) {
        const auto p = vector<2>(b[i], key + ".band[" + std::to_string(i) + "]");
        if (i > 0 && !(p[0] > f.band.back().first))
          fail(b[i], key + ".band[" + std::to_string(i) + "]", "expected times strictly increasing");
        f.band.emplace_back(p[0], p[1]);
      }
      if (!k.count("tolerance")) fail(n, key + ".tolerance", "missing (the band's half-width)");
    } else if (k.count("band")) {
      fail(k["band"], key + ".band", "only statistic band takes a band");
    }
    if (k.count("expected")) f.expected = number(k["expected"], key + ".expected");
    if (k.count("tolerance")) f.tolerance = non_negative(k["tolerance"], key + ".tolerance", "tolerance");
    if (k.count("at_most")) f.at_most = number(k["at_most"], key + ".at_most");
    if (k.count("at_least")) f.at_least = number(k["at_least"], key + ".at_least");
    if (f.expected.has_value() != (f.tolerance.has_value() && f.statistic != FigureStatistic::Band))
      fail(n, key, "expected and tolerance go together");
    if (!f.tolerance && !f.at_most && !f.at_least) fail(n, key, "expected one of expected/tolerance, at_most, at_least");
    if (f.at_most && f.at_least && *f.at_least > *f.at_most) fail(n, key, "at_least is above at_most");
    if (k.count("unit")) f.unit = text(k["unit"], key + ".unit");
    f.why = text(k["why"], key + ".why");
    if (k.count("source")) f.source = text(k["source"], key + ".source");
    return f;
  }

  std::string base_dir_;
};

}  // namespace

std::string TraceTime::text() const {
  if (event.empty()) return fmt(offset_s) + " s";
  if (offset_s == 0.0) return event;
  return event + (offset_s > 0 ? " + " : " - ") + fmt(std::abs(offset_s)) + " s";
}

std::string_view to_string(FigureStatistic s) {
  for (const auto& n : kStatistics)
    if (n.statistic == s) return n.name;
  return "?";
}

std::string_view paper_figures_yaml() {
  return {pivotal_paper_figures_yaml, static_cast<std::size_t>(pivotal_paper_figures_yaml_end - pivotal_paper_figures_yaml)};
}

Reference parse_reference(std::string_view yaml_text, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = detail::load_yaml(yaml_text, source);
  return ReferenceReader(source, base_dir).read(root);
}

const Reference& paper_figures() {
  static const Reference r = parse_reference(paper_figures_yaml(), "paper-figures", ".");
  return r;
}

double paper_figure(std::string_view id) {
  for (const ReferenceFigure& f : paper_figures().figures)
    if (f.id == id && f.expected) return *f.expected;
  PIVOTAL_DEMAND_MSG(false, "paper_figure: no figure of that id with an expected value in paper_figures.yaml");
  return 0.0;
}

Reference load_reference(const std::string& arg) {
  if (arg == "paper-figures") return parse_reference(paper_figures_yaml(), "paper-figures", ".");
  const std::filesystem::path p(arg);
  const std::string ext = p.extension().string();
  if (ext == ".csv") {
    if (!std::filesystem::is_regular_file(p)) throw InputError(arg, 0, 0, "cannot read the reference trace (no such file)");
    Reference r;
    r.kind = Reference::Kind::Trace;
    r.source = arg;
    r.name = p.stem().string();
    r.trace_path = p;
    return r;
  }
  if (ext == ".yaml" || ext == ".yml") {
    const std::string text = read_text_file(p);
    return parse_reference(text, arg, p.parent_path().string().empty() ? "." : p.parent_path().string());
  }
  throw InputError(arg, 0, 0, "expected a reference trace (.csv), a reference file (.yaml) or 'paper-figures'");
}

}  // namespace pivotal::models
