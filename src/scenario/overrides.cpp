// `--set` overrides and the one-document check of a scenario's text.
#include <algorithm>
#include <sstream>

#include "scenario/yaml_reader.hpp"

namespace tethys::detail {

namespace {

// One step of an override's path: a key (a link's name in the list of links), "*" (every entry
// that has the next step's key), or a key followed by "[i]" (element i, from 0, of a list).
struct PathStep {
  std::string key;  // empty for "[i]" alone and for "*"
  bool wildcard = false;
  long index = -1;  // >= 0: an element of a list
};

std::vector<PathStep> parsePath(const std::string& assignment, const std::string& path) {
  std::vector<PathStep> steps;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    PathStep st;
    const auto bracket = part.find('[');
    if (bracket != std::string::npos) {
      const auto close = part.find(']', bracket);
      const std::string digits = close == std::string::npos
                                     ? std::string()
                                     : part.substr(bracket + 1, close - bracket - 1);
      const bool numeric =
          !digits.empty() && digits.size() <= 9 &&
          std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!numeric || close + 1 != part.size())
        throw ScenarioError(
            "--set " + assignment, path,
            "'" + part + "': an index is a whole number in brackets, e.g. links[0]");
      st.index = std::stol(digits);
      part = part.substr(0, bracket);
    }
    if (part == "*") {
      if (st.index >= 0)
        throw ScenarioError("--set " + assignment, path, "'*[i]': use '*' or an index, not both");
      st.wildcard = true;
    } else {
      st.key = part;
    }
    if (st.key.empty() && !st.wildcard && st.index < 0)
      throw ScenarioError("--set " + assignment, path, "empty key in the path");
    steps.push_back(st);
  }
  if (steps.empty()) throw ScenarioError("--set " + assignment, path, "empty key in the path");
  return steps;
}

std::string linkNames(const YAML::Node& list) {
  std::string names;
  for (auto e : list)
    if (e.IsMap() && e["name"]) names += (names.empty() ? "" : ", ") + e["name"].Scalar();
  return names;
}

// Sets the value at the end of the path. Replaces the key's alternatives (duration_s replaces
// duration_orbits, ...).
void setValue(YAML::Node& section, const std::string& key, const YAML::Node& value) {
  static const std::vector<std::pair<std::string, std::string>> exclusive = {
      {"duration_s", "duration_orbits"},
      {"altitude_km", "semi_major_axis_km"},
      {"rigid", "tether"}};
  for (const auto& [a, b] : exclusive) {
    if (key == a && section[b]) section.remove(b);
    if (key == b && section[a]) section.remove(a);
  }
  section[key] = value;
}

struct OverrideWalk {
  const std::string& assignment;
  const std::string& path;
  const std::vector<PathStep>& steps;
  const std::string& value_text;
  std::vector<OverrideValue>& out;

  [[noreturn]] void fail(const std::string& message) const {
    throw ScenarioError("--set " + assignment, path, message);
  }

  YAML::Node parsedValue() const {
    try {
      return YAML::Load(value_text);
    } catch (const YAML::Exception& e) {
      fail(std::string("cannot read the value: ") + e.what());
    }
  }

  // Follows steps[i..] from the section `cur` (walked: the path so far, for messages).
  void walk(YAML::Node cur, size_t i, const std::string& walked) {
    const PathStep& st = steps[i];
    const bool last = i + 1 == steps.size();
    std::string here = walked;
    if (!here.empty()) here += '.';
    here += st.wildcard ? std::string("*") : st.key;
    if (st.index >= 0) {
      here += '[';
      here += std::to_string(st.index);
      here += ']';
    }
    if (!cur.IsMap() && !cur.IsSequence())
      fail("'" + walked + "' is a value, not a section: it has no key '" +
           (st.wildcard ? std::string("*") : st.key) + "'");
    if (st.wildcard) {
      if (last)
        fail("'*' stands for sections, so a key must follow it, e.g. links.*.tether.damping=0");
      const PathStep& next = steps[i + 1];
      if (next.wildcard || next.key.empty())
        fail("'*' is followed by a key, e.g. links.*.rigid.mass_kg");
      const size_t before = out.size();
      if (cur.IsSequence()) {
        for (auto e : cur)
          if (e.IsMap() && e[next.key]) walk(e, i + 1, here);
      } else {
        for (auto kv : cur)
          if (kv.second.IsMap() && kv.second[next.key]) walk(kv.second, i + 1, here);
      }
      if (out.size() == before) fail("no entry of '" + walked + "' has the key '" + next.key + "'");
      return;
    }
    YAML::Node next;
    if (cur.IsSequence()) {  // a list of links: addressed by name
      if (st.key.empty()) fail("'" + walked + "' is a list: its element is " + walked + "[i]");
      bool matched = false;
      for (auto e : cur)
        if (e.IsMap() && e["name"] && e["name"].Scalar() == st.key) {
          next.reset(e);
          matched = true;
        }
      if (!matched) fail("unknown link '" + st.key + "' (links are: " + linkNames(cur) + ")");
      if (st.index >= 0) fail("'" + here + "': a link is not a list");
      if (last) fail("a link is set key by key, e.g. " + path + ".rigid.mass_kg=500");
      walk(next, i + 1, here);
      return;
    }
    if (st.key.empty()) fail("'" + walked + "' is a section, not a list: it has no element [i]");
    if (st.index >= 0) {  // key[i]: element i of the list at key
      const YAML::Node list = cur[st.key];
      if (!list || !list.IsSequence())
        fail("'" + walked + (walked.empty() ? "" : ".") + st.key + "' is not a list");
      if (st.index >= static_cast<long>(list.size()))
        fail("'" + here + "': the list has " + std::to_string(list.size()) +
             " elements (indices from 0)");
      YAML::Node element = list[static_cast<size_t>(st.index)];
      if (last) {
        if (element.IsMap()) fail("a link is set key by key, e.g. " + path + ".rigid.mass_kg=500");
        const YAML::Node v = parsedValue();
        YAML::Node mutable_list = cur[st.key];
        mutable_list[static_cast<size_t>(st.index)] = v;
        out.push_back({v, assignment});
        return;
      }
      walk(element, i + 1, here);
      return;
    }
    if (last) {
      const YAML::Node v = parsedValue();
      setValue(cur, st.key, v);
      out.push_back({v, assignment});
      return;
    }
    if (!cur[st.key]) cur[st.key] = YAML::Node(YAML::NodeType::Map);
    walk(cur[st.key], i + 1, here);
  }
};

}  // namespace

// "a.b.c=value": links addressed by name, by index (links[0]) or all at once (links.*.x, the
// links that have x). Returns the values' nodes (for locating errors in them).
std::vector<OverrideValue> applyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + assignment, "",
                        "expected PATH=VALUE, e.g. simulation.duration_s=600");
  const std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const std::vector<PathStep> steps = parsePath(assignment, path);
  std::vector<OverrideValue> out;
  OverrideWalk w{assignment, path, steps, value, out};
  w.walk(root, 0, "");
  return out;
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
