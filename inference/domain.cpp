#include "inference/domain.hpp"

#include <algorithm>

#include "inference/unit.hpp"

namespace situate {

namespace {
template <class T>
const T* find_by_id(const std::vector<T>& v, std::string_view id) {
  auto it = std::find_if(v.begin(), v.end(), [&](const T& x) { return x.id == id; });
  return it == v.end() ? nullptr : &*it;
}
}  // namespace

const Location* Domain::location(std::string_view id) const {
  return find_by_id(locations, id);
}
const Item* Domain::item(std::string_view id) const {
  if (const Item* i = find_by_id(items, id)) return i;
  const std::string_view product = product_of(id);
  return product == id ? nullptr : find_by_id(items, product);
}
const SkillSpec* Domain::skill(std::string_view n) const {
  for (const auto& s : skills)
    if (s.name == n) return &s;
  return nullptr;
}

bool Domain::declares_failure(const FailureKind& k) const {
  if (k.none() || parse_failure_kind(k.name())) return true;
  return std::any_of(failure_kinds.begin(), failure_kinds.end(),
                     [&](const auto& f) { return f.first == k.name(); });
}

double value_of(const Domain& d, const ValueSpec& v, const Bindings& b) {
  if (v.attribute.empty()) return v.constant;
  const Term* of = b.find(v.of);
  if (!of) return v.fallback;
  const Item* item = d.item(of->str());
  if (!item) return v.fallback;
  auto it = item->attributes.find(v.attribute);
  return it == item->attributes.end() ? v.fallback : it->second;
}

bool Domain::in_catalogue(std::string_view id) const {
  return std::find(catalogue.begin(), catalogue.end(), id) != catalogue.end();
}
const Category* Domain::category(std::string_view id) const {
  return find_by_id(categories, id);
}

bool Domain::is_handover(std::string_view location) const {
  return std::find(robot.handover.begin(), robot.handover.end(), location) != robot.handover.end();
}

const PrimitiveSchema* Domain::primitive(std::string_view n) const {
  for (const auto& p : planning.primitives)
    if (p.name == n) return &p;
  return nullptr;
}

const GoalActionSchema* Domain::goal_action(std::string_view n) const {
  for (const auto& g : planning.goal_actions)
    if (g.name == n) return &g;
  return nullptr;
}

std::string Domain::home_of(std::string_view item_id) const {
  const Item* i = item(item_id);
  if (!i) return {};
  const Category* c = category(i->category);
  return c ? c->location : std::string{};
}

double Domain::travel(std::string_view from, std::string_view to) const {
  if (from == to) return 0.0;
  const std::string a(from), b(to);
  if (auto it = travel_costs.find({a, b}); it != travel_costs.end()) return it->second;
  if (auto it = travel_costs.find({b, a}); it != travel_costs.end()) return it->second;
  const Location* la = location(from);
  const Location* lb = location(to);
  if (!la || !lb) return 0.0;
  return (la->position - lb->position).norm();
}

FactBase Domain::static_facts() const {
  FactBase kb;
  for (const auto& l : locations) kb.add(Term("location", {Term(l.id)}));
  for (const auto& a : robot.arms) kb.add(Term("arm", {Term(a)}));
  for (const auto& i : items) {
    kb.add(Term("item", {Term(i.id)}));
    kb.add(Term("category", {Term(i.id), Term(i.category)}));
    if (const std::string home = home_of(i.id); !home.empty())
      kb.add(Term("belongs", {Term(i.id), Term(home)}));
  }
  for (const auto& f : facts) kb.add(f);
  return kb;
}

std::set<std::pair<std::string, std::size_t>> Domain::predicates() const {
  std::set<std::pair<std::string, std::size_t>> out = {
      {"location", 1}, {"arm", 1},         {"item", 1},    {"category", 2},
      {"belongs", 2},  {"believed_at", 2}, {"holding", 2}, {"free", 1},
      {"robot_at", 1}, {"requested", 1},   {"lost", 1}};
  const auto add = [&](const Term& t) {
    if (t.functor == "not" && t.arity() == 1)
      return out.emplace(t.args[0].functor, t.args[0].arity()), void();
    out.emplace(t.functor, t.arity());
  };
  const auto add_all = [&](const std::vector<Term>& ts) {
    for (const auto& t : ts) add(t);
  };
  add_all(facts);
  for (const auto& p : perceivable) add(p.pattern);
  if (diagnosis.observes) add(*diagnosis.observes);
  for (const auto& r : diagnosis.rules) {
    add(r.action);
    add_all(r.produces);
    add_all(r.requires_);
    add_all(r.unless);
    add_all(r.supported_by);
  }
  for (const auto& r : decision.rules) {
    add_all(r.premises);
    add_all(r.unless);
  }
  for (const auto& p : planning.primitives) {
    add_all(p.pre);
    add_all(p.pre_not);
    add_all(p.add);
    add_all(p.del);
  }
  for (const auto& g : planning.goal_actions) add_all(g.where);
  return out;
}

}  // namespace situate
