#include "inference/task/beliefs.hpp"

#include <algorithm>
#include <utility>

#include "inference/primitive_effects.hpp"
#include "inference/stock.hpp"

namespace situate {

namespace {
// "soda in right, cereal in left", "nothing", over arm -> item.
std::string grip_text(const std::map<std::string, std::string>& holding) {
  std::string out;
  for (const auto& [arm, item] : holding) out += (out.empty() ? "" : ", ") + item + " in " + arm;
  return out.empty() ? "nothing" : out;
}
}  // namespace

Beliefs::Beliefs(const Domain& domain, WorldState initial)
    : domain_(domain), state_(std::move(initial)), static_facts_(domain.static_facts()) {
  if (state_.robot_at.empty()) state_.robot_at = domain_.robot.home;
  if (!state_.own_beliefs && state_.beliefs.empty()) state_.beliefs = state_.report;
  state_.own_beliefs = true;
}

void Beliefs::adopt(const SharedBeliefs& shared, std::vector<std::string> reserved) {
  state_.report = shared.report;
  state_.beliefs = shared.beliefs;
  state_.own_beliefs = shared.own_beliefs || state_.own_beliefs;
  state_.observations = shared.observations;
  state_.handed_over = shared.handed_over;
  state_.facts = shared.facts;
  state_.retracted = shared.retracted;
  state_.reserved = std::move(reserved);
  if (!last_own_) return;
  auto& obs = state_.observations;
  for (auto it = obs.rbegin(); it != obs.rend(); ++it)
    if (it->at == last_own_->at && it->seen == last_own_->seen) {
      Observation mine = std::move(*it);
      obs.erase(std::next(it).base());
      obs.push_back(std::move(mine));
      break;
    }
}

FactBase Beliefs::knowledge() const {
  FactBase kb = static_facts(domain_, state_);
  for (const auto& f : state_.retracted) kb.erase(f);
  for (const auto& f : state_.facts) kb.add(f);
  for (const auto& p : state_.beliefs)
    kb.add(Term("believed_at", {Term(p.item), Term(p.location)}));
  for (const auto& [arm, item] : state_.holding) kb.add(Term("holding", {Term(arm), Term(item)}));
  if (!state_.robot_at.empty()) kb.add(Term("robot_at", {Term(state_.robot_at)}));
  for (const auto& r : state_.requests) kb.add(Term("requested", {Term(r)}));
  return kb;
}

std::vector<Term> Beliefs::known_facts() const {
  std::vector<Term> out;
  for (const auto& f : static_facts_.facts())
    if (std::find(state_.retracted.begin(), state_.retracted.end(), f) == state_.retracted.end())
      out.push_back(f);
  for (const auto& f : state_.facts)
    if (!static_facts_.contains(f)) out.push_back(f);
  return out;
}

void Beliefs::grasped(const std::string& arm, const std::string& unit) {
  std::string into = arm;
  if (into.empty())
    for (const auto& a : domain_.robot.arms)
      if (!state_.holding.count(a)) {
        into = a;
        break;
      }
  state_.holding[into] = unit;
  erase_belief(unit);
  const std::string& at = state_.robot_at;
  if (!placed_by_robot_[at].erase(unit)) taken_by_robot_[at].insert(unit);
}

void Beliefs::released(const std::string& unit) {
  std::erase_if(state_.holding, [&](const auto& kv) { return kv.second == unit; });
  const std::string& at = state_.robot_at;
  if (domain_.item(unit)) set_belief(unit, at);  // at a hand-over place: it is gone
  if (!domain_.is_handover(at) && !taken_by_robot_[at].erase(unit))
    placed_by_robot_[at].insert(unit);
}

// The robot's own state, kept by the skills, aside: inference/primitive_effects.hpp.
void Beliefs::apply_known_effects(const PrimitiveSchema& prim, const Bindings& b) {
  std::vector<Term> facts = known_facts();
  const FactChange change = apply_effects(prim, b, facts);
  for (const auto& d : change.deleted) forget(d);
  for (const auto& a : change.added) know(a);
}

std::vector<std::string> Beliefs::seen_units(const std::vector<std::string>& products,
                                             const std::vector<std::string>& wanted) const {
  return name_seen(domain_, state_, state_.robot_at, products, wanted);
}

void Beliefs::observe(const std::string& at, const std::vector<std::string>& seen,
                      const std::vector<Term>& facts) {
  Observation obs;
  obs.at = at;
  const auto& placed = placed_by_robot_[at];
  for (const auto& s : seen)
    if (!placed.count(s)) obs.seen.emplace_back(s);
  for (const auto& t : taken_by_robot_[at])
    if (std::find(seen.begin(), seen.end(), t) == seen.end()) obs.seen.emplace_back(t);
  // A domain that reads no items on places (no `observes` pattern) observes facts.
  if (!domain_.diagnosis.observes) obs.seen.insert(obs.seen.end(), facts.begin(), facts.end());
  last_own_ = obs;
  state_.observations.push_back(std::move(obs));
  // What perception can see here and did not is not here any more; what it saw is known.
  const std::vector<Term> known = known_facts();
  for (const auto& v : domain_.perceivable) {
    const auto gone = [&](const Term& fact) {
      Bindings b;
      if (!match(v.pattern, fact, b)) return false;
      if (v.at)
        if (const Term* place = b.find(*v.at); !place || place->str() != at) return false;
      return std::find(facts.begin(), facts.end(), fact) == facts.end();
    };
    for (const auto& k : known)
      if (gone(k)) forget(k);
  }
  for (const auto& f : facts) know(f);
  // Beliefs follow the sighting: what is seen is here, what was believed here and is not
  // seen is not.
  std::erase_if(state_.beliefs, [&](const Placement& p) {
    return p.location == at && std::find(seen.begin(), seen.end(), p.item) == seen.end();
  });
  for (const auto& s : seen)
    if (domain_.item(s)) set_belief(s, at);
}

void Beliefs::know(const Term& fact) {
  std::erase(state_.retracted, fact);
  if (!static_facts_.contains(fact) &&
      std::find(state_.facts.begin(), state_.facts.end(), fact) == state_.facts.end())
    state_.facts.push_back(fact);
}

void Beliefs::forget(const Term& fact) {
  std::erase(state_.facts, fact);
  if (static_facts_.contains(fact) &&
      std::find(state_.retracted.begin(), state_.retracted.end(), fact) == state_.retracted.end())
    state_.retracted.push_back(fact);
}

std::string Beliefs::follow_robot(const std::string& at,
                                  const std::map<std::string, std::string>& holding) {
  std::string noticed;
  if (domain_.location(at) && at != state_.robot_at) {
    noticed = "at " + at + " (believed at " + state_.robot_at + ")";
    state_.robot_at = at;
  }
  // The products held, whichever arm: with the same product in both hands, the robot may put
  // down from either arm the one the task means.
  std::map<std::string, std::string> believed;  // arm -> product, as the robot reports it
  std::vector<std::string> believed_products, reported_products;
  for (const auto& [arm, unit] : state_.holding) {
    believed[arm] = std::string(product_of(unit));
    believed_products.push_back(believed[arm]);
  }
  for (const auto& [arm, item] : holding) reported_products.emplace_back(product_of(item));
  std::sort(believed_products.begin(), believed_products.end());
  std::sort(reported_products.begin(), reported_products.end());
  if (believed_products != reported_products) {
    noticed += (noticed.empty() ? "" : ", ") + std::string("holding ") + grip_text(holding) +
               " (believed " + grip_text(believed) + ")";
    std::map<std::string, std::string> held = held_units(holding);
    for (const auto& [arm, unit] : held) erase_belief(unit);  // in a hand: at no place
    state_.holding = std::move(held);
  }
  return noticed;
}

void Beliefs::take_robot(const std::string& at, const std::map<std::string, std::string>& holding) {
  if (domain_.location(at)) state_.robot_at = at;
  state_.holding = held_units(holding);
}

// An item at a hand-over place is with the person it was handed to: it has left the world
// and is believed nowhere. Anywhere else it is (back) in the world.
void Beliefs::set_belief(const std::string& item, const std::string& location) {
  if (domain_.is_handover(location)) {
    erase_belief(item);
    if (std::find(state_.handed_over.begin(), state_.handed_over.end(), item) ==
        state_.handed_over.end())
      state_.handed_over.push_back(item);
    return;
  }
  std::erase(state_.handed_over, item);
  for (auto& p : state_.beliefs)
    if (p.item == item) {
      p.location = location;
      return;
    }
  state_.beliefs.push_back({item, location});
}

void Beliefs::erase_belief(const std::string& item) {
  std::erase_if(state_.beliefs, [&](const Placement& p) { return p.item == item; });
}

// A product reported at a place is one of its units: the one believed there, else one
// believed nowhere, else one moved from elsewhere (name_seen); soda.2 is that unit.
std::string Beliefs::reported(const std::string& product, const std::string& location,
                              bool report) {
  std::string unit = placed_unit(product, location, Term());
  if (report) {
    std::erase_if(state_.report, [&](const Placement& p) { return p.item == unit; });
    state_.report.push_back({unit, location});
  }
  set_belief(unit, location);
  return unit;
}

// In a domain whose observations are facts (no items on places: the puddle) the facts the
// hypothesis produces are believed too (a broken pipe leaks).
void Beliefs::accept(const DiagnosisResult& d) {
  const auto world = hypothesized_world(domain_, state_, d);  // before the beliefs change
  state_.beliefs.clear();
  for (const auto& [item, loc] : world) state_.beliefs.push_back({item, loc});
  if (domain_.diagnosis.observes) return;
  for (const auto& a : d.best.actions)
    for (const auto& f : a.produces)
      if (f.is_ground()) know(f);
}

// A unit they name (soda.2); the one a pending question where(U) asked about; else as if seen
// there (name_seen: the one believed there, else one believed nowhere, else one from elsewhere).
std::string Beliefs::placed_unit(const std::string& item, const std::string& location,
                                 const Term& question) const {
  if (unit_index(item) > 1) return item;
  if (question.functor == "where" && question.arity() == 1 &&
      product_of(question.args[0].str()) == item)
    return question.args[0].str();
  return name_seen(domain_, state_, location, {item}).front();
}

// An arm still holding the product it held keeps its unit; another is named as if seen where
// the robot is.
std::map<std::string, std::string> Beliefs::held_units(
    const std::map<std::string, std::string>& reported) const {
  std::map<std::string, std::string> out;
  std::vector<std::string> arms, products;
  for (const auto& [arm, product] : reported) {
    const auto it = state_.holding.find(arm);
    if (it != state_.holding.end() && product_of(it->second) == product_of(product)) {
      out[arm] = it->second;
    } else if (domain_.item(product)) {
      arms.push_back(arm);
      products.push_back(product);
    } else {
      out[arm] = product;
    }
  }
  WorldState rest = state_;
  rest.holding = out;
  const std::vector<std::string> units = name_seen(domain_, rest, state_.robot_at, products);
  for (std::size_t i = 0; i < arms.size(); ++i) out[arms[i]] = units[i];
  return out;
}

void Beliefs::request(const std::string& unit) {
  if (!requested(unit)) state_.requests.push_back(unit);
}

bool Beliefs::requested(const std::string& unit) const {
  return std::find(state_.requests.begin(), state_.requests.end(), unit) != state_.requests.end();
}

Term Beliefs::heard_as_units(Term heard) const {
  if (heard.functor == "request" && heard.arity() == 1 && heard.args[0].is_atom() &&
      domain_.item(heard.args[0].functor) && unit_index(heard.args[0].functor) == 1)
    heard.args[0] = Term(serving_unit(domain_, state_, heard.args[0].functor));
  return heard;
}

bool Beliefs::holds_only(const Term& command) const {
  return std::all_of(state_.holding.begin(), state_.holding.end(), [&](const auto& kv) {
    return std::any_of(command.args.begin(), command.args.end(),
                       [&](const Term& a) { return a.str() == kv.second; });
  });
}

// Units are interchangeable; what the robot put down or took follows the swap.
std::optional<std::string> Beliefs::serve_from_spare_units(const DiagnosisResult& d) {
  const auto is_requested = [&](const std::string& u) { return requested(u); };
  if (std::none_of(d.best.lost.begin(), d.best.lost.end(), is_requested))
    return std::nullopt;  // the usual case
  const auto world = hypothesized_world(domain_, state_, d);
  std::optional<std::string> why;
  for (const auto& lost : d.best.lost) {
    if (!requested(lost)) continue;
    for (const auto& [unit, place] : world) {
      if (unit == lost || product_of(unit) != product_of(lost) || requested(unit) ||
          domain_.is_handover(place))
        continue;
      swap_units(state_, lost, unit);
      for (auto* by : {&placed_by_robot_, &taken_by_robot_})
        for (auto& [at, units] : *by) {
          const bool had_lost = units.erase(lost) > 0, had_unit = units.erase(unit) > 0;
          if (had_lost) units.insert(unit);
          if (had_unit) units.insert(lost);
        }
      why = lost + " is nowhere it could be, " + unit + " is at " + place +
            ": that one is the customer's";
      break;
    }
  }
  return why;
}

}  // namespace situate
