// Actions as JSON (action_json.hpp).
#include "run/action_json.hpp"

#include <cstdlib>
#include <stdexcept>

#include "tethys/limits.hpp"

namespace tethys {

using nlohmann::json;

json actionJson(const EventAction& action) {
  switch (action.kind) {
    case ActionKind::kStop:
      return "stop";
    case ActionKind::kLock:
    case ActionKind::kUnlock:
    case ActionKind::kRelease:
    case ActionKind::kStick:
    case ActionKind::kCurrentOff:
    case ActionKind::kCurrentOn:
      return {{actionName(action.kind), action.link}};
    case ActionKind::kSlip:
      return {{"slip", {{"tether", action.link}, {"direction", action.direction}}}};
    case ActionKind::kCut: {
      json cut = {{"tether", action.link}, {"at_xi", action.at_xi}};
      if (action.length_at_cut > 0.0) cut["length_m"] = action.length_at_cut;  // (a run's)
      return {{"cut", cut}};
    }
    case ActionKind::kSet: {
      json set = json::object();
      for (const ParameterAssignment& a : action.set) {
        const ParameterValue& v = a.value;
        switch (v.kind) {
          case ParameterValue::Kind::kNumber:
            set[a.path()] = v.number;
            break;
          case ParameterValue::Kind::kVector:
            set[a.path()] = {v.vector.x(), v.vector.y(), v.vector.z()};
            break;
          case ParameterValue::Kind::kChoice:
            set[a.path()] = v.choice;
            break;
        }
      }
      return {{"set", set}};
    }
  }
  return nullptr;
}

EventAction actionFromJson(const json& j) {
  if (j.is_string() && j.get<std::string>() == "stop") return EventAction::stop();
  if (!j.is_object() || j.size() != 1)
    throw std::invalid_argument(
        "an action is \"stop\" or an object with one of lock, unlock, set, release, cut, stick, "
        "slip, current_off, current_on");
  const std::string kind = j.begin().key();
  const json& value = j.begin().value();
  if (kind == "lock" || kind == "unlock" || kind == "stick" || kind == "current_off" ||
      kind == "current_on") {
    if (!value.is_string()) throw std::invalid_argument(kind + ": expected a tether's name");
    const std::string tether = value.get<std::string>();
    return kind == "lock"          ? EventAction::lock(tether)
           : kind == "unlock"      ? EventAction::unlock(tether)
           : kind == "current_off" ? EventAction::currentOff(tether)
           : kind == "current_on"  ? EventAction::currentOn(tether)
                                   : EventAction::stick(tether);
  }
  if (kind == "slip") {
    if (!value.is_object() || value.size() != 2 || !value.contains("tether") ||
        !value["tether"].is_string() || !value.contains("direction") ||
        !value["direction"].is_number_integer() ||
        std::abs(value["direction"].get<long long>()) != 1)
      throw std::invalid_argument("slip: expected {\"tether\": NAME, \"direction\": 1 or -1}");
    return EventAction::slip(value["tether"].get<std::string>(),
                             static_cast<int>(value["direction"].get<long long>()));
  }
  if (kind == "release") {
    if (!value.is_string()) throw std::invalid_argument("release: expected a body's name");
    return EventAction::release(value.get<std::string>());
  }
  if (kind == "cut") {
    const bool length = value.is_object() && value.contains("length_m");
    if (!value.is_object() || value.size() != (length ? 3u : 2u) || !value.contains("tether") ||
        !value["tether"].is_string() || !value.contains("at_xi") || !value["at_xi"].is_number() ||
        (length && !value["length_m"].is_number()))
      throw std::invalid_argument(
          "cut: expected {\"tether\": NAME, \"at_xi\": X} (and \"length_m\": L in a run's "
          "history)");
    EventAction cut =
        EventAction::cut(value["tether"].get<std::string>(), value["at_xi"].get<double>());
    if (length) {
      cut.length_at_cut = value["length_m"].get<double>();
      if (!(cut.length_at_cut > 0.0 && cut.length_at_cut <= limits::kMaxLengthScale))
        throw std::invalid_argument("cut: length_m must be positive, at most 1e8 m");
    }
    if (!(cut.at_xi >= 0.0 && cut.at_xi <= 1.0))
      throw std::invalid_argument("cut: at_xi must be in [0, 1]");
    return cut;
  }
  if (kind != "set" || !value.is_object() || value.empty())
    throw std::invalid_argument("unknown action '" + kind + "'");
  std::vector<ParameterAssignment> set;
  for (auto it = value.begin(); it != value.end(); ++it) {
    const std::string& path = it.key();
    const json& v = it.value();
    ParameterAssignment a;
    if (!a.setPath(path))
      throw std::invalid_argument("set: '" + path + "' is not a path links.NAME.KEY");
    if (v.is_number()) {
      a.value.number = v.get<double>();
    } else if (v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() &&
               v[2].is_number()) {
      a.value.kind = ParameterValue::Kind::kVector;
      a.value.vector = Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    } else if (v.is_string()) {
      a.value.kind = ParameterValue::Kind::kChoice;
      a.value.choice = v.get<std::string>();
    } else {
      throw std::invalid_argument("set: '" + path + "' has no number, vector or name");
    }
    set.push_back(std::move(a));
  }
  return EventAction::assign(std::move(set));
}

}  // namespace tethys
