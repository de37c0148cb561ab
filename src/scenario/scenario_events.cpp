// The scenario's `events:` (docs/scenario.md "Events"): each event's name, its one trigger and
// its actions, refused with their location when wrong. Their columns are checked against the
// compiled model (validateEvents, from compileScenario).
#include <cstdlib>
#include <set>
#include <string>

#include "scenario/yaml_reader.hpp"

namespace tethys::detail {

namespace {

bool isNumber(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// A `set`'s value: a number, three numbers, or a name (the key's table says which it needs).
ParameterValue readValue(Reader& r, const YAML::Node& n, const std::string& key) {
  ParameterValue v;
  if (n.IsSequence()) {
    v.kind = ParameterValue::Kind::kVector;
    v.vector = r.vec3(n, key);
  } else if (n.IsScalar() && isNumber(n.Scalar())) {
    v.number = r.number(n, key);
  } else {
    v.kind = ParameterValue::Kind::kChoice;
    v.choice = r.text(n, key);
  }
  return v;
}

// `set: {links.NAME.KEY: VALUE, ...}` (the paths of `--set`).
std::vector<ParameterAssignment> readSet(Reader& r, const YAML::Node& n, const std::string& path) {
  r.requireMapping(n, path);
  if (n.size() == 0) r.fail(n, path, "expected one or more 'links.NAME.KEY: VALUE'");
  std::vector<ParameterAssignment> set;
  for (const auto& kv : n) {
    const std::string text = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    const std::string key = path + "." + text;
    r.record(key, kv.second);
    ParameterAssignment a;
    if (!a.setPath(text))
      r.fail(kv.first, key, "expected a path links.NAME.KEY (as --set writes it)");
    a.value = readValue(r, kv.second, key);
    set.push_back(std::move(a));
  }
  return set;
}

// One action: `stop`, `{lock: TETHER}`, `{unlock: TETHER}`, `{set: {...}}`, `{release: BODY}`
// or `{cut: {tether: TETHER, at_xi: X}}`.
EventAction readAction(Reader& r, const YAML::Node& n, const std::string& path) {
  const std::string forms =
      "stop, {lock: TETHER}, {unlock: TETHER}, {set: {links.NAME.KEY: VALUE}}, "
      "{release: BODY} or {cut: {tether: TETHER, at_xi: X}}";
  if (n.IsScalar()) {
    if (n.Scalar() != "stop") r.fail(n, path, "expected " + forms + ", got '" + n.Scalar() + "'");
    return EventAction::stop();
  }
  if (!n.IsMap() || n.size() != 1) r.fail(n, path, "expected one action: " + forms);
  r.allowKeys(n, path, {"lock", "unlock", "set", "release", "cut"});
  if (const YAML::Node t = r.optional(n, path, "release"))
    return EventAction::release(r.text(t, path + ".release"));
  if (const YAML::Node c = r.optional(n, path, "cut")) {
    const std::string key = path + ".cut";
    r.requireMapping(c, key);
    r.allowKeys(c, key, {"tether", "at_xi"});
    const std::string tether = r.text(r.required(c, key, "tether"), key + ".tether");
    const YAML::Node at = r.required(c, key, "at_xi");
    const double xi = r.number(at, key + ".at_xi");
    if (!(xi >= 0.0 && xi <= 1.0)) r.fail(at, key + ".at_xi", "must be in [0, 1]");
    return EventAction::cut(tether, xi);
  }
  if (const YAML::Node t = r.optional(n, path, "lock"))
    return EventAction::lock(r.text(t, path + ".lock"));
  if (const YAML::Node t = r.optional(n, path, "unlock"))
    return EventAction::unlock(r.text(t, path + ".unlock"));
  return EventAction::assign(readSet(r, r.required(n, path, "set"), path + ".set"));
}

EventSpec readEvent(Reader& r, const YAML::Node& n, const std::string& path,
                    std::set<std::string>& names) {
  r.allowKeys(n, path, {"name", "time_s", "when", "after", "once", "actions"});
  EventSpec e;
  const YAML::Node name = r.required(n, path, "name");
  e.name = r.text(name, path + ".name");
  if (!isSafeName(e.name, false))
    r.fail(name, path + ".name",
           "1 to 64 letters, digits, '_' or '-', starting with a letter or digit");
  if (!names.insert(e.name).second)
    r.fail(name, path + ".name", "event '" + e.name + "' is named twice");
  const YAML::Node time = r.optional(n, path, "time_s"), when = r.optional(n, path, "when"),
                   after = r.optional(n, path, "after");
  if ((time ? 1 : 0) + (when ? 1 : 0) + (after ? 1 : 0) != 1)
    r.fail(n, path, "give one trigger: time_s, when or after");
  if (time) {
    e.trigger = EventTrigger::kTime;
    e.time = r.number(time, path + ".time_s");
    if (!(e.time >= 0.0)) r.fail(time, path + ".time_s", "must be >= 0");
  } else if (when) {
    e.trigger = EventTrigger::kCondition;
    const std::string text = r.text(when, path + ".when");
    try {
      e.condition = parseEventCondition(text);
    } catch (const EventConditionError& err) {
      r.fail(when, path + ".when",
             err.message + " (at character " + std::to_string(err.offset + 1) + " of \"" + text +
                 "\")");
    }
  } else {
    const std::string key = path + ".after";
    r.allowKeys(after, key, {"event", "delay_s"});
    e.trigger = EventTrigger::kAfter;
    e.after = r.text(r.required(after, key, "event"), key + ".event");
    e.delay = r.number(after, key, "delay_s", 0.0);
    if (!(e.delay >= 0.0)) r.fail(after, key + ".delay_s", "must be >= 0");
  }
  if (const YAML::Node once = r.optional(n, path, "once")) {
    e.once = r.boolean(once, path + ".once");
    if (!e.once && !when) r.fail(once, path + ".once", "only a condition (`when`) can repeat");
  }
  const YAML::Node actions = r.required(n, path, "actions");
  if (!actions.IsSequence())
    r.fail(actions, path + ".actions", "expected a list of actions, e.g. [stop] ([] to record)");
  for (size_t i = 0; i < actions.size(); ++i)
    e.actions.push_back(readAction(r, actions[i], path + ".actions[" + std::to_string(i) + "]"));
  return e;
}

}  // namespace

std::vector<EventSpec> readEvents(Reader& r, const YAML::Node& n) {
  if (!n.IsSequence()) r.fail(n, "events", "expected a list of events (- name: ...)");
  std::vector<EventSpec> events;
  std::set<std::string> names;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string path = "events[" + std::to_string(i) + "]";
    r.record(path, n[i]);
    events.push_back(readEvent(r, n[i], path, names));
  }
  return events;
}

}  // namespace tethys::detail
