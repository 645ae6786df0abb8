#include "robot/sim/world.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <set>
#include <type_traits>

#include "inference/primitive_effects.hpp"
#include "inference/unit.hpp"
#include "robot/vision/exact_camera.hpp"
#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"

namespace situate::sim {

using nlohmann::json;

const std::set<std::string>& world_keys() {
  static const std::set<std::string> keys = {
      "description", "robot", "robots", "contents", "report", "facts", "known", "outcomes", "seed"};
  return keys;
}

Result<WorldSpec> parse_world(const json& j, const Domain& domain, const std::string& source) {
  auto fault = [&](const std::string& pointer, std::string message) {
    return Error{source, pointer, std::move(message)};
  };
  // The schema first (shapes, types, the outcomes, unknown keys); then what only the domain
  // can tell. The shape checks below stay, so the reader never trusts what it reads.
  if (auto e = validate(j, schemas::world_schema_json, source)) return *e;
  if (!j.is_object()) return fault("", "a world file is a JSON object");
  WorldSpec w;
  for (const auto& [key, value] : j.items())
    if (!world_keys().count(key)) return fault(pointer_join("", key), "unknown key '" + key + "'");
  if (j.contains("description")) {
    if (!j["description"].is_string()) return fault("/description", "must be a string");
    w.description = j["description"].get<std::string>();
  }
  if (j.contains("robot")) {
    const json& r = j["robot"];
    if (!r.is_object() || !r.contains("at") || !r["at"].is_string())
      return fault("/robot", "the robot is {\"at\": LOCATION}");
    w.robot_at = r["at"].get<std::string>();
    if (!domain.location(w.robot_at))
      return fault("/robot/at", "unknown location '" + w.robot_at + "'");
  }
  if (j.contains("robots")) {
    const json& rs = j["robots"];
    if (!rs.is_object()) return fault("/robots", "robots are {NAME: {\"at\": LOCATION}}");
    for (const auto& [name, r] : rs.items()) {
      const std::string p = pointer_join("/robots", name);
      if (!r.is_object() || !r.contains("at") || !r["at"].is_string())
        return fault(p, "a robot is {\"at\": LOCATION}");
      const std::string at = r["at"].get<std::string>();
      if (!domain.location(at))
        return fault(pointer_join(p, "at"), "unknown location '" + at + "'");
      w.robots_at[name] = at;
    }
  }
  if (j.contains("contents")) {
    const json& c = j["contents"];
    if (!c.is_object()) return fault("/contents", "contents map locations to lists of items");
    for (const auto& [loc, items] : c.items()) {
      const std::string p = pointer_join("/contents", loc);
      if (!domain.location(loc)) return fault(p, "unknown location '" + loc + "'");
      if (!items.is_array()) return fault(p, "a list of item ids");
      auto& list = w.contents[loc];
      for (std::size_t i = 0; i < items.size(); ++i) {
        // A product, once per unit ("soda", "soda"), or {"item": "soda", "count": 12}.
        const std::string ip = pointer_join(p, i);
        const json& e = items[i];
        const bool counted = e.is_object() && e.contains("item") && e["item"].is_string();
        if (!e.is_string() && !counted)
          return fault(ip, "an item id, or {\"item\": ITEM, \"count\": N}");
        const auto item = (counted ? e["item"] : e).get<std::string>();
        const std::string at = counted ? pointer_join(ip, "item") : ip;
        if (!domain.item(item)) return fault(at, "unknown item '" + item + "'");
        if (product_of(item) != item)
          return fault(at, "the world holds products: '" + item + "' names a unit of " +
                               std::string(product_of(item)) +
                               " (the robot's beliefs name units; the world has " +
                               std::string(product_of(item)) + " once per unit, or with a count)");
        const std::int64_t count = counted ? e.value("count", std::int64_t{1}) : 1;
        if (count < 0 || count > 10000)
          return fault(pointer_join(ip, "count"), "a count from 0 to 10000");
        list.insert(list.end(), static_cast<std::size_t>(count), item);
      }
    }
  }
  if (j.contains("report")) {
    const json& r = j["report"];
    if (!r.is_array()) return fault("/report", "a list of {\"item\": ITEM, \"at\": LOCATION}");
    UnitNamer units;  // a report of a count names that many units (inference/unit.hpp)
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::string p = pointer_join("/report", i);
      const json& e = r[i];
      if (!e.is_object() || !e.contains("item") || !e["item"].is_string() || !e.contains("at") ||
          !e["at"].is_string())
        return fault(p, "a report entry is {\"item\": ITEM, \"at\": LOCATION}");
      const std::string item = e["item"].get<std::string>(), at = e["at"].get<std::string>();
      if (!domain.item(item)) return fault(pointer_join(p, "item"), "unknown item '" + item + "'");
      if (!domain.location(at))
        return fault(pointer_join(p, "at"), "unknown location '" + at + "'");
      const std::int64_t count = e.contains("count") && e["count"].is_number_integer()
                                     ? e["count"].get<std::int64_t>()
                                     : 1;
      if (count < 1 || count > 10000)
        return fault(pointer_join(p, "count"), "a count from 1 to 10000");
      for (std::int64_t k = 0; k < count; ++k) {
        std::string unit = units.name(item);
        if (unit.empty())
          return fault(pointer_join(p, "item"), "the unit '" + item + "' is reported twice");
        w.report.push_back({std::move(unit), at});
      }
    }
  }
  const auto predicates = domain.predicates();
  for (const char* key : {"facts", "known"}) {
    if (!j.contains(key)) continue;
    const json& list = j[key];
    const std::string p = pointer_join("", key);
    if (!list.is_array()) return fault(p, "a list of ground facts, e.g. \"puddle(door)\"");
    auto& out = std::string_view(key) == "facts" ? w.facts : w.known;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string fp = pointer_join(p, i);
      if (!list[i].is_string()) return fault(fp, "a fact, e.g. \"puddle(door)\"");
      auto t = parse_term(list[i].get<std::string>());
      if (!t) return fault(fp, t.error().message);
      if (!t->is_ground())
        return fault(fp, "a fact must be ground (no variables): '" + t->str() + "'");
      if (!predicates.count({t->functor, t->arity()}))
        return fault(fp, "the domain cannot express '" + t->str() +
                             "': no rule, primitive or fact of '" + domain.name + "' speaks of " +
                             t->functor + "/" + std::to_string(t->arity()));
      out.push_back(std::move(t).value());
    }
  }
  if (j.contains("outcomes")) {
    const json& o = j["outcomes"];
    if (o != "certain" && o != "seeded")
      return fault("/outcomes", "outcomes are \"certain\" or \"seeded\"");
    w.seeded_outcomes = o == "seeded";
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) return fault("/seed", "a non-negative integer");
    w.seed = j["seed"].get<std::uint64_t>();
  }
  return w;
}

Result<WorldSpec> load_world_file(const std::string& path, const Domain& domain) {
  auto j = read_json_file(path);
  if (!j) return j.error();
  return parse_world(*j, domain, path);
}

namespace {

std::string listed(const std::vector<vision::Recognized>& seen) {
  std::string out;
  char conf[16];
  for (const auto& s : seen) {
    std::snprintf(conf, sizeof conf, " %.2f", s.confidence);
    out += (out.empty() ? "" : ", ") + s.item + conf;
  }
  return out;
}

}  // namespace

Truth initial_truth(const Domain& domain, const WorldSpec& spec) {
  Truth t;
  t.contents = spec.contents;
  const FactBase statics = domain.static_facts();
  t.facts.assign(statics.facts().begin(), statics.facts().end());
  for (const auto& f : spec.facts)
    if (std::find(t.facts.begin(), t.facts.end(), f) == t.facts.end()) t.facts.push_back(f);
  return t;
}

SimWorld::SimWorld(const Domain& domain, const WorldSpec& spec,
                   std::unique_ptr<vision::Camera> camera)
    : SimWorld(domain, spec, std::make_shared<LocalTruth>(initial_truth(domain, spec)),
               kDefaultRobot, std::move(camera)) {}

SimWorld::SimWorld(const Domain& domain, WorldSpec spec, std::shared_ptr<TruthHost> truth,
                   std::string name, std::unique_ptr<vision::Camera> camera)
    : domain_(domain),
      spec_(std::move(spec)),
      truth_(std::move(truth)),
      name_(std::move(name)),
      rng_(spec_.seed),
      camera_(camera ? std::move(camera) : std::make_unique<vision::ExactCamera>()) {
  truth_->transact([&](Truth& t) {
    if (t.bodies.count(name_)) return;
    const auto it = spec_.robots_at.find(name_);
    Body& b = t.bodies[name_];
    b.at = it != spec_.robots_at.end() ? it->second
           : spec_.robot_at.empty()    ? domain_.robot.home
                                       : spec_.robot_at;
  });
}

template <class F>
auto SimWorld::with_truth(F f) const {
  using R = std::invoke_result_t<F, Truth&, Body&>;
  if constexpr (std::is_void_v<R>) {
    truth_->transact([&](Truth& t) { f(t, t.bodies[name_]); });
  } else {
    std::optional<R> out;
    truth_->transact([&](Truth& t) { out.emplace(f(t, t.bodies[name_])); });
    return std::move(*out);
  }
}

std::string SimWorld::robot_at() const {
  return with_truth([](Truth&, Body& me) { return me.at; });
}
std::map<std::string, std::string> SimWorld::holding() const {
  return with_truth([](Truth&, Body& me) { return me.holding; });
}
std::map<std::string, int> SimWorld::handed_over() const {
  return with_truth([](Truth& t, Body&) { return t.handed_over; });
}
std::vector<Term> SimWorld::facts() const {
  return with_truth([](Truth& t, Body&) { return t.facts; });
}
Truth SimWorld::truth() const {
  return with_truth([](Truth& t, Body&) { return t; });
}
std::optional<RobotWhereabouts> SimWorld::whereabouts() {
  return with_truth([](Truth&, Body& me) { return RobotWhereabouts{me.at, me.holding}; });
}
void SimWorld::arrive(const std::string& location) {
  with_truth([&](Truth&, Body& me) { me.at = location; });
}

FactBase SimWorld::true_knowledge(const Truth& t, const Body& me) const {
  FactBase kb;
  for (const auto& f : t.facts) kb.add(f);
  kb.add(Term("robot_at", {Term(me.at)}));
  for (const auto& a : domain_.robot.arms) {
    auto it = me.holding.find(a);
    if (it == me.holding.end())
      kb.add(Term("free", {Term(a)}));
    else
      kb.add(Term("holding", {Term(a), Term(it->second)}));
  }
  for (const auto& [loc, items] : t.contents)
    for (const auto& i : items) kb.add(Term("believed_at", {Term(i), Term(loc)}));
  return kb;
}

// The true facts perception can see from here (Domain::perceivable).
std::vector<Term> SimWorld::facts_seen_here(const Truth& t, const Body& me) const {
  std::vector<Term> out;
  for (const auto& f : t.facts)
    for (const auto& v : domain_.perceivable) {
      Bindings b;
      if (!match(v.pattern, f, b)) continue;
      if (v.at) {
        const Term* place = b.find(*v.at);
        if (!place || place->str() != me.at) continue;
      }
      out.push_back(f);
      break;
    }
  return out;
}

// The success probability of the domain's primitive that `skill` performs (move, go, pick, ...);
// 1 when no primitive is performed by it.
double SimWorld::success_of(const Term& skill) const {
  const auto by = performed_by(domain_, skill);
  return by ? value_of(domain_, by->primitive->success, by->bindings) : 1.0;
}

// What the domain's primitive performed by a usual skill changes besides the robot's own state.
void SimWorld::follow_effects(Truth& t, const Body& me, const Term& skill) {
  const auto by = performed_by(domain_, skill);
  if (!by) return;
  if (auto applied = primitive_applies(*by->primitive, true_knowledge(t, me), by->bindings, me.at))
    apply_effects(*by->primitive, *applied, t.facts);
}

SkillResult SimWorld::skill(const std::string& name, const std::vector<Term>& args) {
  const Term skill(name, args);
  log_.push_back(skill.str());
  SkillResult r;
  const auto by = performed_by(domain_, skill);
  if (!by) {
    r.failure = FailureKind::kOther;
    r.detail = "no primitive of the domain is performed by the skill " + skill.str();
    return r;
  }
  const PrimitiveSchema* prim = by->primitive;
  FailureKind k{};
  if (injected(name, args.empty() ? "" : args[0].str(), k)) {
    r.failure = k;
    r.detail = skill.str() + " failed (injected)";
    return r;
  }
  with_truth([&](Truth& t, Body& me) {
    const auto applied = primitive_applies(*prim, true_knowledge(t, me), by->bindings, me.at);
    if (!applied) {
      r.failure = FailureKind::kOther;
      r.detail = skill.str() + " cannot be done here: the preconditions of " + prim->name +
                 " do not hold at " + me.at;
      return;
    }
    if (!draw(value_of(domain_, prim->success, *applied))) {
      r.failure = FailureKind::kOther;
      r.detail = skill.str() + " did not work this time";
      return;
    }
    r.observed = apply_effects(*prim, *applied, t.facts).added;
    r.detail = r.observed.empty() ? skill.str() + " done"
                                  : skill.str() + " done: " + r.observed.front().str();
  });
  return r;
}

bool SimWorld::draw(double p) {
  if (!spec_.seeded_outcomes) return true;
  // 53 random bits, the same on every platform (unlike std::uniform_real_distribution).
  const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  return u < p;
}

bool SimWorld::injected(const std::string& command, const std::string& arg, FailureKind& kind) {
  for (auto& inj : injections_) {
    if (inj.times <= 0 || inj.command != command || (!inj.arg.empty() && inj.arg != arg)) continue;
    --inj.times;
    kind = inj.kind;
    return true;
  }
  return false;
}

void SimWorld::inject(const std::string& command, FailureKind kind, int times,
                      const std::string& arg) {
  injections_.push_back({command, arg, std::move(kind), times});
}

std::vector<std::string> SimWorld::contents(const std::string& location) const {
  return with_truth([&](Truth& t, Body&) {
    auto it = t.contents.find(location);
    return it == t.contents.end() ? std::vector<std::string>{} : it->second;
  });
}

namespace {

// One unit of `item` out of `location`; false: none there.
bool take(Truth& t, const std::string& item, const std::string& location) {
  auto& list = t.contents[location];
  const auto it = std::find(list.begin(), list.end(), item);
  if (it == list.end()) return false;
  list.erase(it);
  return true;
}

}  // namespace

void SimWorld::put(const std::string& item, const std::string& location) {
  // One unit moves: from where it is, if it is anywhere (the first such place).
  with_truth([&](Truth& t, Body&) {
    for (auto& [loc, list] : t.contents)
      if (take(t, item, loc)) break;
    t.contents[location].push_back(item);
  });
}

RobotResult SimWorld::move(const std::string& location) {
  RobotResult r = depart(location);
  if (r.ok()) arrive(location);
  return r;
}

double SimWorld::travel_time(const std::string& location) const {
  const std::string at = robot_at();
  if (!domain_.location(location) || !domain_.location(at) || location == at) return 0.0;
  return domain_.travel(at, location) * domain_.planning.time_per_distance;
}

RobotResult SimWorld::depart(const std::string& location) {
  log_.push_back("move(" + location + ")");
  RobotResult r;
  if (!domain_.location(location))
    return {FailureKind::kNavigationFailed, "no such place: " + location, ""};
  if (location == robot_at()) return r;
  FailureKind k{};
  if (injected("move", location, k)) return {k, "the way to " + location + " is blocked", ""};
  if (!draw(success_of(Term("navigate", {Term(location)}))))
    return {FailureKind::kNavigationFailed, "lost the way to " + location, ""};
  return r;
}

SearchResult SimWorld::search(const std::string& item) {
  log_.push_back("search(" + item + ")");
  SearchResult r;
  FailureKind k{};
  const bool failed = injected("search", item, k);
  // The camera sees the truth only through recognition; a camera that sees nothing (the
  // injected "camera" fault) gives a blind frame, and recognition finds nothing in it.
  const bool blind = failed && k == FailureKind::kNothingSeen;
  std::string at;
  std::vector<std::string> here;
  with_truth([&](Truth& t, Body& me) {
    at = me.at;
    if (auto it = t.contents.find(at); it != t.contents.end()) here = it->second;
    if (!blind) r.facts = facts_seen_here(t, me);
  });
  recognized_ = camera_->look(here, spec_.seed * 0x9e3779b97f4a7c15ull + ++looks_, blind, at);
  for (const auto& s : recognized_) r.seen.push_back(s.item);
  const std::string recognized =
      recognized_.empty() ? "" : " (recognized " + listed(recognized_) + ")";
  if (failed && !blind) {
    r.failure = k;
    r.detail = "the camera failed" + recognized;
    return r;
  }
  if (r.seen.empty() && r.facts.empty()) {
    r.failure = FailureKind::kNothingSeen;
    r.detail = blind ? "the camera failed: a dark frame" : "nothing is seen at " + at;
  } else if (!item.empty() && std::find(r.seen.begin(), r.seen.end(), item) == r.seen.end()) {
    r.failure = FailureKind::kNotFound;
    r.detail = item + " is not at " + at + recognized;
  } else {
    r.detail = recognized_.empty() ? "seen" : "recognized " + listed(recognized_);
    for (const auto& f : r.facts) r.detail += (r.detail == "seen" ? " " : ", ") + f.str();
  }
  return r;
}

RobotResult SimWorld::grasp(const std::string& item) {
  log_.push_back("grasp(" + item + ")");
  // Whether it is here, the draw and the taking are one change of the truth: two robots at one
  // shelf never take its last unit both.
  return with_truth([&](Truth& t, Body& me) -> RobotResult {
    const auto& here = t.contents[me.at];
    if (std::find(here.begin(), here.end(), item) == here.end())
      return {FailureKind::kNotGrasped, item + " is not here to take", ""};
    std::string arm;
    for (const auto& a : domain_.robot.arms)
      if (!me.holding.count(a)) {
        arm = a;
        break;
      }
    if (arm.empty()) return {FailureKind::kNotGrasped, "both arms are busy", ""};
    FailureKind k{};
    if (injected("grasp", item, k)) return {k, item + " slipped", ""};
    const Term skill("grasp", {Term(item)});
    if (!draw(success_of(skill))) return {FailureKind::kNotGrasped, item + " slipped", ""};
    follow_effects(t, me, skill);  // the rest of what taking it changes: the broom no longer stored
    take(t, item, me.at);          // one unit of it
    me.holding[arm] = item;
    return {FailureKind::kNone, "", arm};
  });
}

RobotResult SimWorld::release(const std::string& item) {
  log_.push_back("release(" + item + ")");
  return with_truth([&](Truth& t, Body& me) -> RobotResult {
    auto it = std::find_if(me.holding.begin(), me.holding.end(),
                           [&](const auto& kv) { return kv.second == item; });
    if (it == me.holding.end()) return {FailureKind::kOther, item + " is not held", ""};
    FailureKind k{};
    if (injected("release", item, k)) return {k, item + " could not be put down", ""};
    follow_effects(t, me,
                   Term("release", {Term(item)}));  // besides where: delivered(soda,customer)
    me.holding.erase(it);
    if (domain_.is_handover(me.at))
      ++t.handed_over[item];  // the customer takes it: it leaves the world
    else
      t.contents[me.at].push_back(item);
    return {};
  });
}

RobotResult SimWorld::say(const std::string& text) {
  said_.push_back(text);
  return {};
}

RobotResult SimWorld::face(Emotion emotion, double intensity) {
  faces_.emplace_back(emotion, intensity);
  return {};
}

ListenResult SimWorld::listen() {
  if (heard_.empty()) return {};
  ListenResult r{true, std::move(heard_.front())};
  heard_.pop_front();
  return r;
}

}  // namespace situate::sim
