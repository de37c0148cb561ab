// `--set` overrides and the one-document check of a scenario's text.
#include <algorithm>
#include <sstream>

#include "yaml_reader.hpp"

namespace tethys::detail {

// "a.b.c=value": links addressed by name. Returns the value's node (for locating errors in it).
OverrideValue applyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + assignment, "",
                        "expected PATH=VALUE, e.g. simulation.duration_s=600");
  const std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  YAML::Node cur;
  cur.reset(root);
  std::string walked;  // the part of the path already followed
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& key = parts[i];
    if (key.empty()) throw ScenarioError("--set " + assignment, path, "empty key in the path");
    if (!cur.IsMap() && !cur.IsSequence())
      throw ScenarioError(
          "--set " + assignment, path,
          "'" + walked + "' is a value, not a section: it has no key '" + key + "'");
    walked += (walked.empty() ? "" : ".") + key;
    if (cur.IsSequence()) {
      YAML::Node found;  // (a default Node is a valid null node: track success separately)
      bool matched = false;
      std::string names;
      for (auto e : cur) {
        if (e.IsMap() && e["name"] && e["name"].Scalar() == key) {
          found.reset(e);
          matched = true;
        }
        if (e.IsMap() && e["name"]) names += (names.empty() ? "" : ", ") + e["name"].Scalar();
      }
      if (!matched)
        throw ScenarioError("--set " + assignment, path,
                            "unknown link '" + key + "' (links are: " + names + ")");
      if (i + 1 == parts.size())
        throw ScenarioError("--set " + assignment, path,
                            "a link is set key by key, e.g. " + path + ".rigid.mass_kg=500");
      cur.reset(found);
      continue;
    }
    if (i + 1 == parts.size()) {
      YAML::Node v;
      try {
        v = YAML::Load(value);
      } catch (const YAML::Exception& e) {
        throw ScenarioError("--set " + assignment, path,
                            std::string("cannot read the value: ") + e.what());
      }
      // An override replaces the key's alternatives (duration_s replaces duration_orbits, ...).
      static const std::vector<std::pair<std::string, std::string>> exclusive = {
          {"duration_s", "duration_orbits"},
          {"altitude_km", "semi_major_axis_km"},
          {"rigid", "tether"}};
      for (const auto& [a, b] : exclusive) {
        if (key == a && cur[b]) cur.remove(b);
        if (key == b && cur[a]) cur.remove(a);
      }
      cur[key] = v;
      return {v, assignment};
    }
    if (!cur[key]) cur[key] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[key];
    cur.reset(next);
  }
  throw ScenarioError("--set " + assignment, path, "nothing to set");  // (unreachable: parts)
}

// The line (1-based) of a YAML document marker that would start a second document, or 0. A
// marker ("---" or "...") at the start of a line always separates documents (block and quoted
// scalars cannot hold one there). One "---" before any content and one "..." after it, followed
// only by comments and blank lines, belong to the first document. (Found by the fuzzer:
// yaml-cpp's LoadAll, which would count the documents, can loop forever on malformed input.)
int secondDocumentLine(const std::string& text) {
  std::istringstream in(text);
  bool content = false, ended = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const bool start = line.rfind("---", 0) == 0 &&
                       (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    const bool end = line.rfind("...", 0) == 0 &&
                     (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    const size_t first = line.find_first_not_of(" \t\r");
    const bool blank = first == std::string::npos || line[first] == '#';
    if (start) {
      if (content || ended) return number;
      const size_t after = line.find_first_not_of(" \t\r", 3);  // "--- value" opens with content
      content = after != std::string::npos && line[after] != '#';
      continue;
    }
    if (end) {
      ended = true;
      continue;
    }
    if (blank) continue;
    if (ended) return number;
    content = true;
  }
  return 0;
}

}  // namespace tethys::detail
