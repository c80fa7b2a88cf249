// The YAML reading that every Pivotal input file shares (scenario, reference figures):
// typed scalars and lists, each problem naming the file, line and key. Internal to
// pivotal::models.
#pragma once

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

#include "pivotal/models/error.h"

namespace pivotal::models::detail {

inline std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

inline std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Parses YAML text; a syntax error is an InputError naming `source`, line and column.
inline YAML::Node load_yaml(std::string_view text, const std::string& source) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp says "bad file" for it (issue 14).
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0,
                     "nested " + std::to_string(e.depth()) +
                         " levels deep, past yaml-cpp's limit (expected a few levels of mappings and lists)");
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0,
                     "not valid YAML: " + e.msg);
  }
}

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& problem) const {
    const auto m = at.Mark();
    const int line = m.line >= 0 ? m.line + 1 : 0;
    const int col = m.column >= 0 ? m.column + 1 : 0;
    throw InputError(file_, line, col, key.empty() ? problem : "'" + key + "': " + problem);
  }

  int line_of(const YAML::Node& n) const { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

  // The keys of `map`, each checked against `allowed`; duplicates and unknown keys fail.
  std::map<std::string, YAML::Node> keys(const YAML::Node& map, const std::string& path,
                                         std::initializer_list<const char*> allowed) {
    if (!map.IsMap()) fail(map, path, "expected a mapping, found " + describe(map));
    std::map<std::string, YAML::Node> out;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, path, "expected a key name, found " + describe(it->first));
      const std::string k = it->first.Scalar();
      const std::string full = path.empty() ? k : path + "." + k;
      bool known = false;
      for (const char* a : allowed) known = known || k == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(it->first, full, "unknown key (expected one of: " + list + ")");
      }
      if (out.count(k)) fail(it->first, full, "appears twice");
      out.emplace(k, it->second);
      lines_[full] = line_of(it->first);
    }
    return out;
  }

  double number(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) fail(n, key, "expected a number, found " + describe(n));
    std::string_view s = n.Scalar();
    // YAML's spellings of the non-finite values, with or without a sign.
    std::string_view unsigned_part = s;
    if (!unsigned_part.empty() && (unsigned_part.front() == '+' || unsigned_part.front() == '-'))
      unsigned_part.remove_prefix(1);
    for (const char* nf : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF"})
      if (unsigned_part == nf) fail(n, key, "expected a finite number, found " + describe(n));
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars takes no '+'; '-' it reads itself
    double v = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      fail(n, key, "expected a number, found " + describe(n));
    if (!std::isfinite(v)) fail(n, key, "expected a finite number, found " + describe(n));
    return v;
  }

  double positive(const YAML::Node& n, const std::string& key, const char* what) {
    const double v = number(n, key);
    if (!(v > 0.0)) fail(n, key, std::string("expected a positive ") + what + ", found " + fmt(v));
    return v;
  }

  // A number within [lo, hi]: `what` names the quantity and its unit, `why` the reason for
  // the bounds (said in the message, so that a user knows which are physical limits).
  double within(const YAML::Node& n, const std::string& key, double lo, double hi, const char* unit, const char* why) {
    const double v = number(n, key);
    if (!(v >= lo && v <= hi))
      fail(n, key, "expected " + fmt(lo) + " to " + fmt(hi) + " " + unit + " (" + why + "), found " + fmt(v));
    return v;
  }

  double non_negative(const YAML::Node& n, const std::string& key, const char* what) {
    const double v = number(n, key);
    if (v < 0.0) fail(n, key, std::string("expected a non-negative ") + what + ", found " + fmt(v));
    return v;
  }

  long integer(const YAML::Node& n, const std::string& key, long lo, long hi) {
    if (!n.IsScalar()) fail(n, key, "expected a whole number, found " + describe(n));
    const std::string& s = n.Scalar();
    long v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      fail(n, key, "expected a whole number, found " + describe(n));
    if (v < lo || v > hi)
      fail(n, key, "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                       ", found " + std::to_string(v));
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& key) {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    fail(n, key, "expected true or false, found " + describe(n));
  }

  std::string text(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, key, "expected a name, found " + describe(n));
    return n.Scalar();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& n, const std::string& key) {
    if (!n.IsSequence() || n.size() != N)
      fail(n, key, "expected a list of " + std::to_string(N) + " numbers, found " +
                       (n.IsSequence() ? "a list of " + std::to_string(n.size()) : describe(n)));
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = number(n[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

 protected:
  std::string file_;
  std::map<std::string, int> lines_;
};

}  // namespace pivotal::models::detail
