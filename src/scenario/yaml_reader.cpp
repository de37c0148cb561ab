#include "scenario/yaml_reader.hpp"

#include <algorithm>

namespace tethys::detail {

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

bool contains(const YAML::Node& tree, const YAML::Node& n) {
  if (tree.is(n)) return true;
  if (tree.IsMap())
    for (const auto& kv : tree)
      if (contains(kv.first, n) || contains(kv.second, n)) return true;
  if (tree.IsSequence())
    for (const auto& e : tree)
      if (contains(e, n)) return true;
  return false;
}

// A name that becomes a file name (the scenario's, for out/<name>) or part of a column name
// (a link's): letters, digits, '_' and '-' (and '.' inside a scenario name), starting with a
// letter or digit, at most 64 characters. Nothing else can escape a directory, break a CSV
// header, or fail to be valid UTF-8 in summary.json.
bool isSafeName(const std::string& s, bool allow_dot) {
  if (s.empty() || s.size() > 64 || !std::isalnum(static_cast<unsigned char>(s[0]))) return false;
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == '_' || c == '-' || (allow_dot && c == '.'))) return false;
  }
  return true;
}

}  // namespace tethys::detail
