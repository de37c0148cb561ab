// The YAML side of scenario reading (private to the library): a Reader that records where
// every key is and converts values with located errors (yaml_reader.cpp), the sections of a
// scenario (scenario_sections.cpp) and `--set` overrides (overrides.cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "tethys/scenario.hpp"

namespace tethys::detail {

/// Levenshtein distance, for "did you mean" suggestions.
size_t editDistance(const std::string& a, const std::string& b);

// Walks the document, recording where each key is, and converts values with clear errors.
// A value put in by `--set`: its nodes are located by the argument, not the file.
struct OverrideValue {
  YAML::Node node;
  std::string assignment;
};

/// Whether node n is tree or inside it.
bool contains(const YAML::Node& tree, const YAML::Node& n);

class Reader {
 public:
  Reader(std::string source, LoadedScenario& out, const std::vector<OverrideValue>& overrides)
      : source_(std::move(source)), out_(out), overrides_(overrides) {}

  std::string where(const YAML::Node& n) const {
    for (const OverrideValue& o : overrides_)
      if (contains(o.node, n)) return "--set " + o.assignment;
    const YAML::Mark m = n.Mark();
    if (m.line < 0) {  // not in the file: a section an override made around its value
      for (const OverrideValue& o : overrides_)
        if (contains(n, o.node)) return "--set " + o.assignment;
      return source_;
    }
    return source_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& msg) const {
    throw ScenarioError(where(n), key, msg);
  }
  void record(const std::string& key, const YAML::Node& n) { out_.locations[key] = where(n); }

  // Refuses a node that is not a mapping where one belongs (a scalar would make yaml-cpp's
  // lookup throw, unlocated): every keyed lookup goes through here first.
  void requireMapping(const YAML::Node& map, const std::string& path) const {
    if (map.IsMap()) return;
    const std::string got = map.IsScalar()     ? "the value '" + map.Scalar() + "'"
                            : map.IsSequence() ? "a list"
                                               : "nothing";
    fail(map, path, "expected a mapping (key: value lines), got " + got);
  }

  // Checks that a mapping has only allowed keys, suggesting the closest one otherwise.
  void allowKeys(const YAML::Node& map, const std::string& path,
                 const std::vector<std::string>& allowed) {
    requireMapping(map, path);
    record(path, map);
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar())
        fail(kv.first, path, "a key must be a plain name (this one is a list or a mapping)");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second)
        fail(kv.first, path.empty() ? key : path + "." + key,
             "key '" + key + "' given twice (YAML would silently keep one of them)");
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string best;
      size_t best_d = 1000;
      for (const auto& a : allowed) {
        const size_t d = editDistance(key, a);
        if (d < best_d) best_d = d, best = a;
      }
      std::string msg = "unknown key '" + key + "'";
      if (best_d <= std::max<size_t>(3, key.size() / 3)) msg += "; did you mean '" + best + "'?";
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      msg += " (valid keys here: " + list + ")";
      // (a key an override added has no place in the file: its value locates it)
      fail(kv.first.Mark().line < 0 ? kv.second : kv.first, path.empty() ? key : path + "." + key,
           msg);
    }
  }

  YAML::Node required(const YAML::Node& map, const std::string& path, const std::string& key) {
    requireMapping(map, path);
    const YAML::Node n = map[key];
    if (!n) fail(map, join(path, key), "missing required key '" + key + "'");
    record(join(path, key), n);
    return n;
  }
  YAML::Node optional(const YAML::Node& map, const std::string& path, const std::string& key) {
    requireMapping(map, path);
    const YAML::Node n = map[key];
    if (n) record(join(path, key), n);
    return n;
  }

  double number(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    if (n.Tag() == "!")  // a quoted scalar: text, even if it reads as a number
      fail(n, key,
           "expected a number, got the quoted text '" + n.Scalar() + "' (remove the quotes)");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, key, "expected a finite number");
      return v;
    } catch (const YAML::BadConversion&) {
      fail(n, key, "expected a number, got '" + n.Scalar() + "'");
    }
  }
  double number(const YAML::Node& map, const std::string& path, const std::string& key,
                double fallback) {
    const YAML::Node n = optional(map, path, key);
    return n ? number(n, join(path, key)) : fallback;
  }
  double requiredNumber(const YAML::Node& map, const std::string& path, const std::string& key) {
    return number(required(map, path, key), join(path, key));
  }
  int integer(const YAML::Node& n, const std::string& key) {
    const double v = number(n, key);
    if (v != std::floor(v) || std::abs(v) > 1e9) fail(n, key, "expected a whole number");
    return static_cast<int>(v);
  }
  std::string text(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) fail(n, key, "expected a text value");
    return n.Scalar();
  }
  /// The value of the option that n names, refused (listing the names) if it names none.
  template <class Value>
  Value choice(const YAML::Node& n, const std::string& key,
               std::initializer_list<std::pair<const char*, Value>> options) {
    const std::string v = text(n, key);
    std::string names;
    size_t i = 0;
    for (const auto& [name, value] : options) {
      if (v == name) return value;
      names += (i == 0 ? "" : i + 1 == options.size() ? " or " : ", ") + std::string(name);
      ++i;
    }
    fail(n, key, "expected " + names + ", got '" + v + "'");
  }
  bool boolean(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar() || n.Tag() == "!") fail(n, key, "expected true or false (unquoted)");
    try {
      return n.as<bool>();
    } catch (const YAML::BadConversion&) {
      fail(n, key, "expected true or false");
    }
  }
  std::vector<double> list(const YAML::Node& n, const std::string& key) {
    if (!n.IsSequence()) fail(n, key, "expected a list of numbers, e.g. [1, 2, 3]");
    std::vector<double> v;
    for (const auto& e : n) v.push_back(number(e, key));
    return v;
  }
  Vec3 vec3(const YAML::Node& n, const std::string& key) {
    const std::vector<double> v = list(n, key);
    if (v.size() != 3) fail(n, key, "expected three numbers [x, y, z]");
    return Vec3(v[0], v[1], v[2]);
  }
  Mat3 mat3(const YAML::Node& n, const std::string& key) {
    if (!n.IsSequence() || n.size() != 3)
      fail(n, key, "expected a 3x3 matrix [[..], [..], [..]] or three principal moments");
    Mat3 m;
    if (n[0].IsScalar()) {  // diagonal
      m = vec3(n, key).asDiagonal();
      return m;
    }
    for (int i = 0; i < 3; ++i) m.row(i) = vec3(n[i], key).transpose();
    return m;
  }
  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

 private:
  std::string source_;
  LoadedScenario& out_;
  const std::vector<OverrideValue>& overrides_;
};

/// A name that is safe as a file name and inside a CSV header (see yaml_reader.cpp).
bool isSafeName(const std::string& s, bool allow_dot);

// Sections of a scenario.
OrbitSpec readOrbit(Reader& r, const YAML::Node& n);
LinkSpec readLink(Reader& r, const YAML::Node& n, size_t index, std::set<std::string>& names);
SimulationSpec readSimulation(Reader& r, const YAML::Node& n, const SystemSpec& system);
std::vector<EventSpec> readEvents(Reader& r, const YAML::Node& n);  // scenario_events.cpp
EnvironmentSpec readEnvironment(Reader& r, const YAML::Node& n);    // scenario_environment.cpp
/// A tether's `current:` (theory.md 11.5): a number [A], or a law with its keys.
TetherCurrentSpec readTetherCurrent(Reader& r, const YAML::Node& n, const std::string& path);

/// "a.b.c=value" applied to root (links addressed by name); returns the value's node.
std::vector<OverrideValue> applyOverride(YAML::Node& root, const std::string& assignment);
/// The line (1-based) of a marker that would start a second YAML document, or 0.
int secondDocumentLine(const std::string& text);

}  // namespace tethys::detail
