#include "inference/stock.hpp"

#include <algorithm>
#include <limits>
#include <set>

namespace situate {

namespace {

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// Every unit the state names, each once, in the order first named: the beliefs (or the
// report), the report, the arms, the observations, the requests, what was handed over.
std::vector<std::string> named_units(const Domain& domain, const WorldState& s) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  const auto add = [&](const std::string& id) {
    if (domain.item(id) && seen.insert(id).second) out.push_back(id);
  };
  for (const auto& p : believed(s)) add(p.item);
  for (const auto& p : s.report) add(p.item);
  for (const auto& [arm, item] : s.holding) add(item);
  for (const auto& o : s.observations)
    for (const auto& t : o.seen)
      if (t.is_atom()) add(t.functor);
  for (const auto& r : s.requests) add(r);
  for (const auto& h : s.handed_over) add(h);
  return out;
}

bool held(const WorldState& s, const std::string& unit) {
  return std::any_of(s.holding.begin(), s.holding.end(),
                     [&](const auto& kv) { return kv.second == unit; });
}

// Where the state believes `unit` is: its location, or nullptr.
const std::string* believed_place(const WorldState& s, const std::string& unit) {
  for (const auto& p : believed(s))
    if (p.item == unit) return &p.location;
  return nullptr;
}

std::size_t highest_index(const std::vector<std::string>& units, std::string_view product) {
  std::size_t k = 0;
  for (const auto& u : units)
    if (product_of(u) == product) k = std::max(k, unit_index(u));
  return k;
}

}  // namespace

std::vector<std::string> further_units(const Domain& domain, const WorldState& state) {
  std::vector<std::string> out;
  for (auto& u : named_units(domain, state))
    if (unit_index(u) > 1) out.push_back(std::move(u));
  return out;
}

FactBase static_facts(const Domain& domain, const WorldState& state) {
  FactBase kb = domain.static_facts();
  for (const auto& u : further_units(domain, state)) {
    const Item* product = domain.item(u);
    kb.add(Term("item", {Term(u)}));
    kb.add(Term("category", {Term(u), Term(product->category)}));
    if (const std::string home = domain.home_of(u); !home.empty())
      kb.add(Term("belongs", {Term(u), Term(home)}));
  }
  return kb;
}

std::vector<std::string> name_seen(const Domain& domain, const WorldState& state,
                                   const std::string& at, const std::vector<std::string>& seen,
                                   const std::vector<std::string>& first) {
  std::vector<std::string> out = seen;
  const std::vector<std::string> known = named_units(domain, state);
  std::map<std::string, std::string> place;  // unit -> where it is believed
  for (const auto& p : believed(state)) place.emplace(p.item, p.location);
  // Per seen product, its candidates best first (by tier: believed here, believed nowhere,
  // believed elsewhere; then searched for, then requested; then the state's order), taken in
  // turn; then new units after the highest index the state knows.
  struct Queue {
    std::vector<std::string> units;
    std::size_t next = 0;
    std::size_t fresh = 0;  // the last new unit's index
  };
  std::map<std::string, Queue> queues;
  const auto queue_of = [&](const std::string& product) -> Queue& {
    auto [it, inserted] = queues.try_emplace(product);
    if (!inserted) return it->second;
    std::vector<std::pair<std::pair<int, int>, std::string>> ranked;
    for (const auto& u : known) {
      if (product_of(u) != product || held(state, u) || contains(state.handed_over, u)) continue;
      const auto where = place.find(u);
      if (where != place.end() && domain.is_handover(where->second)) continue;
      const int tier = where == place.end() ? 1 : where->second == at ? 0 : 2;
      const int wanted = contains(first, u) ? 0 : contains(state.requests, u) ? 1 : 2;
      ranked.push_back({{tier, wanted}, u});
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& r : ranked) it->second.units.push_back(std::move(r.second));
    it->second.fresh = highest_index(known, product);
    return it->second;
  };
  for (auto& s : out) {
    if (!domain.item(s)) continue;
    const std::string product(product_of(s));
    Queue& q = queue_of(product);
    s = q.next < q.units.size() ? q.units[q.next++] : unit_name(product, ++q.fresh);
  }
  return out;
}

std::string serving_unit(const Domain& domain, const WorldState& state, std::string_view product) {
  const auto free = [&](const std::string& u) {
    return product_of(u) == product && !contains(state.requests, u) &&
           !contains(state.handed_over, u) && !contains(state.reserved, u);
  };
  // The unit the way to it and on to a hand-over place is shortest for; the first of equals.
  const auto way = [&](const std::string& place) {
    double hand_over =
        domain.robot.handover.empty() ? 0.0 : std::numeric_limits<double>::infinity();
    for (const auto& h : domain.robot.handover)
      hand_over = std::min(hand_over, domain.travel(place, h));
    return (state.robot_at.empty() ? 0.0 : domain.travel(state.robot_at, place)) + hand_over;
  };
  const Placement* best = nullptr;
  double best_way = 0.0;
  for (const auto& p : believed(state)) {
    if (!free(p.item) || domain.is_handover(p.location)) continue;
    const double w = way(p.location);
    if (!best || w < best_way - 1e-9) best = &p, best_way = w;
  }
  if (best) return best->item;
  for (const auto& [arm, item] : state.holding)
    if (free(item)) return item;
  const std::vector<std::string> known = named_units(domain, state);
  for (const auto& u : known)
    if (free(u) && !believed_place(state, u)) return u;
  return unit_name(product, highest_index(known, product) + 1);
}

void swap_units(WorldState& s, const std::string& a, const std::string& b) {
  const auto swap = [&](std::string& x) {
    if (x == a)
      x = b;
    else if (x == b)
      x = a;
  };
  for (auto& p : s.report) swap(p.item);
  for (auto& p : s.beliefs) swap(p.item);
  for (auto& [arm, item] : s.holding) swap(item);
  for (auto& o : s.observations)
    for (auto& t : o.seen)
      if (t.is_atom()) swap(t.functor);
  for (auto& h : s.handed_over) swap(h);
}

std::map<std::string, int> units_in_stock(const Domain& domain, const WorldState& state) {
  std::map<std::string, int> out;
  for (const auto& p : believed(state))
    if (!domain.is_handover(p.location)) ++out[std::string(product_of(p.item))];
  for (const auto& [arm, item] : state.holding) ++out[std::string(product_of(item))];
  // What another robot of the fleet carries is believed nowhere, and still in stock.
  for (const auto& u : state.reserved)
    if (!believed_place(state, u) && !held(state, u) && !contains(state.handed_over, u))
      ++out[std::string(product_of(u))];
  return out;
}

}  // namespace situate
