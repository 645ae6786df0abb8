#include "schemas/state_io.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string_view>
#include <utility>

#include "inference/unit.hpp"
#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"

namespace situate {
namespace {

using nlohmann::json;

// As in domain_io.cpp: the first fault ends the reading; caught in parse_state.
struct Fault {
  Error error;
};

class StateReader {
 public:
  StateReader(const Domain& domain, const std::string& source) : domain_(domain), source_(source) {}

  WorldState read(const json& j) {
    WorldState s;
    const json& robot = j.at("robot");
    s.robot_at = robot.at("at").get<std::string>();
    require_location(s.robot_at, "/robot/at");
    if (robot.contains("holding")) read_holding(robot["holding"], s);
    if (j.contains("report")) s.report = placements(j["report"], "/report");
    if (j.contains("beliefs")) {  // given, even as []: the robot's own (none: the report stands)
      s.beliefs = placements(j["beliefs"], "/beliefs");
      s.own_beliefs = true;
    }
    if (j.contains("observations")) read_observations(j["observations"], s);
    s.requests = items(j, "requests");
    s.handed_over = items(j, "handed_over");
    if (j.contains("facts")) {
      const json& list = j["facts"];
      for (std::size_t i = 0; i < list.size(); ++i) {
        s.facts.push_back(fact(list[i], pointer_join("/facts", i)));
      }
    }
    if (j.contains("retracted")) {
      const json& list = j["retracted"];
      for (std::size_t i = 0; i < list.size(); ++i)
        s.retracted.push_back(fact(list[i], pointer_join("/retracted", i)));
    }
    return s;
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, std::string message) const {
    throw Fault{Error{source_, pointer, std::move(message)}};
  }

  std::vector<std::string> items(const json& j, const char* key) const {
    std::vector<std::string> out;
    if (!j.contains(key)) return out;
    const json& list = j[key];
    UnitNamer units;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string pointer = pointer_join(pointer_join("", key), i);
      auto item = list[i].get<std::string>();
      require_item(item, pointer);
      out.push_back(unit(units, item, pointer));
    }
    return out;
  }

  void require_location(const std::string& id, const std::string& pointer) const {
    const bool known = std::any_of(domain_.locations.begin(), domain_.locations.end(),
                                   [&](const Location& l) { return l.id == id; });
    if (!known) fail(pointer, "unknown location '" + id + "' in domain '" + domain_.name + "'");
  }

  // An item of the domain, or a unit of one (soda.2).
  void require_item(const std::string& id, const std::string& pointer) const {
    if (!domain_.item(id))
      fail(pointer, "unknown item '" + id + "' in domain '" + domain_.name + "'");
  }

  Term fact(const json& j, const std::string& pointer) const {
    auto t = parse_term_at(j.get<std::string>(), source_, pointer);
    if (!t) throw Fault{t.error()};
    if (!t->is_ground()) fail(pointer, "a fact must be ground (no variables): '" + t->str() + "'");
    return std::move(t).value();
  }

  void read_holding(const json& holding, WorldState& s) const {
    const auto& arms = domain_.robot.arms;
    UnitNamer units;  // two arms holding "soda" hold two sodas
    for (const auto& [arm, value] : holding.items()) {
      const std::string pointer = pointer_join("/robot/holding", arm);
      if (std::find(arms.begin(), arms.end(), arm) == arms.end()) {
        fail(pointer, "the robot has no arm '" + arm + "'");
      }
      const auto item = value.get<std::string>();
      require_item(item, pointer);
      std::string u = units.name(item);
      if (u.empty())
        for (const auto& [other, held] : s.holding)
          if (held == item) fail(pointer, "'" + item + "' is already held by arm '" + other + "'");
      s.holding[arm] = std::move(u);
    }
  }

  std::string unit(UnitNamer& units, const std::string& id, const std::string& pointer) const {
    std::string u = units.name(id);
    if (u.empty()) fail(pointer, "the unit '" + id + "' is named twice in this list");
    return u;
  }

  // Placements; one with a count of n places n units of its product (inference/unit.hpp).
  std::vector<Placement> placements(const json& list, const std::string& base) const {
    std::vector<Placement> out;
    UnitNamer units;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = pointer_join(base, i);
      const std::string item = list[i].at("item").get<std::string>();
      const std::string at = list[i].at("at").get<std::string>();
      require_item(item, pointer_join(p, "item"));
      require_location(at, pointer_join(p, "at"));
      const int count = list[i].value("count", 1);
      if (count > 1 && product_of(item) != item)
        fail(pointer_join(p, "count"), "a count is for a product ('" +
                                           std::string(product_of(item)) +
                                           "'), not for its unit '" + item + "'");
      for (int k = 0; k < count; ++k)
        out.push_back({unit(units, item, pointer_join(p, "item")), at});
    }
    return out;
  }

  void read_observations(const json& list, WorldState& s) const {
    // With an observes pattern, `seen` names items (read through the pattern); without one
    // (a puddle at the door) it lists facts.
    const bool items_seen = domain_.diagnosis.observes.has_value();
    // A unit is seen at one place (the robot's own moves aside, which the observations leave
    // out): a product named in an observation is a unit not seen at another place, so sodas on
    // two shelves are different sodas; looking at the same place again may see the same ones.
    std::map<std::string, std::set<std::string>> seen_at;  // place -> units seen there
    for (std::size_t i = 0; i < list.size() && items_seen; ++i)
      if (list[i].contains("at") && list[i]["at"].is_string())
        for (const auto& e : list[i].at("seen"))
          if (e.is_string() && product_of(e.get<std::string>()) != e.get<std::string>())
            seen_at[list[i]["at"].get<std::string>()].insert(e.get<std::string>());
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = pointer_join("/observations", i);
      Observation obs;
      if (list[i].contains("at")) {
        obs.at = list[i]["at"].get<std::string>();
        require_location(*obs.at, pointer_join(p, "at"));
      }
      const json& seen = list[i].at("seen");
      UnitNamer units;
      const std::string place = obs.at.value_or("");
      for (const auto& [other, us] : seen_at)
        if (other != place)
          for (const auto& u : us) units.reserve(u);
      for (std::size_t k = 0; k < seen.size(); ++k) {
        const std::string sp = pointer_join(pointer_join(p, "seen"), k);
        if (items_seen) {
          auto item = seen[k].get<std::string>();
          require_item(item, sp);
          std::string u = unit(units, item, sp);
          if (obs.at) seen_at[place].insert(u);
          obs.seen.emplace_back(std::move(u));
        } else {
          obs.seen.push_back(fact(seen[k], sp));
        }
      }
      s.observations.push_back(std::move(obs));
    }
  }

  const Domain& domain_;
  const std::string& source_;
};

json placements_to_json(const std::vector<Placement>& list) {
  json out = json::array();
  for (const auto& p : list) out.push_back({{"item", p.item}, {"at", p.location}});
  return out;
}

json terms_to_json(const std::vector<Term>& list) {
  json out = json::array();
  for (const auto& t : list) out.push_back(t.str());
  return out;
}

}  // namespace

Result<WorldState> parse_state(const nlohmann::json& j, const Domain& domain,
                               const std::string& source) {
  if (auto e = validate(j, schemas::state_schema_json, source)) return *e;
  try {
    return StateReader(domain, source).read(j);
  } catch (const Fault& f) {
    return f.error;
  } catch (const nlohmann::json::exception& e) {
    // The schema admitted something the reader did not expect: a bug, but still a value.
    return Error{source, "", std::string("cannot read the state: ") + e.what()};
  }
}

Result<WorldState> load_state_file(const std::string& path, const Domain& domain) {
  auto j = read_json_file(path);
  if (!j) return j.error();
  return parse_state(*j, domain, path);
}

nlohmann::json state_to_json(const WorldState& state) {
  json holding = json::object();
  for (const auto& [arm, item] : state.holding) holding[arm] = item;
  json observations = json::array();
  for (const auto& obs : state.observations) {
    json o = {{"seen", terms_to_json(obs.seen)}};
    if (obs.at) o["at"] = *obs.at;
    observations.push_back(std::move(o));
  }
  json requests = json::array();
  for (const auto& r : state.requests) requests.push_back(r);
  json out = {
      {"robot", {{"at", state.robot_at}, {"holding", std::move(holding)}}},
      {"report", placements_to_json(state.report)},
      {"observations", std::move(observations)},
      {"requests", std::move(requests)},
      {"facts", terms_to_json(state.facts)},
  };
  // Only beliefs of the robot's own, even none; without them the report stands (no key).
  if (state.own_beliefs || !state.beliefs.empty())
    out["beliefs"] = placements_to_json(state.beliefs);
  if (!state.retracted.empty()) out["retracted"] = terms_to_json(state.retracted);
  if (!state.handed_over.empty()) out["handed_over"] = state.handed_over;
  return out;
}

}  // namespace situate
