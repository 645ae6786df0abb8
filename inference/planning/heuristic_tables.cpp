#include "inference/planning/heuristic_tables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace situate::planning {

namespace {

// risk_weight x -ln(success).
double risk(const Task& t, const GroundOp& op) {
  return t.risk * -std::log(std::max(op.success, 1e-12));
}

// Floyd-Warshall in place over an nl x nl table of direct costs (kInfinite: no edge).
void close_paths(std::vector<Cost>& d, std::size_t nl) {
  for (std::size_t m = 0; m < nl; ++m)
    for (std::size_t a = 0; a < nl; ++a)
      for (std::size_t b = 0; b < nl; ++b)
        if (d[a * nl + m] < kInfinite && d[m * nl + b] < kInfinite)
          d[a * nl + b] = std::min(d[a * nl + b], d[a * nl + m] + d[m * nl + b]);
}

}  // namespace

double own_cost(const Task& t, const GroundOp& op) {
  return op.time + risk(t, op);
}

// before(o) is a bit set over the bag's entries, the least fixpoint of the rule at evaluate
// ("Possible groundings"); a grounding is impossible when its own non-repeatable entry must
// precede it, or a precondition no possible grounding adds is false at the start. Pruning
// one can make others impossible: to the fixpoint again.
IdVector<OpId, char> possible_ops(const Task& t) {
  const std::size_t no = t.ops.size(), nb = t.bag.size(), nf = t.facts.size();
  const std::size_t w = (nb + 63) / 64;
  IdVector<OpId, char> possible(no, 1);
  IdVector<FactId, char> initially(nf, 0);
  for (const FactId f : t.initial) initially[f] = 1;
  IdVector<OpId, std::vector<std::uint64_t>> before(no, std::vector<std::uint64_t>(w, 0));
  std::vector<std::uint64_t> acc(w), meet(w);
  for (bool pruned = true; pruned;) {
    IdVector<FactId, std::vector<OpId>> adders(nf);
    for (const OpId o : t.ops.ids())
      if (possible[o])
        for (const FactId f : t.ops[o].add) adders[f].push_back(o);
    for (bool changed = true; changed;) {
      changed = false;
      for (const OpId o : t.ops.ids()) {
        if (!possible[o]) continue;
        std::fill(acc.begin(), acc.end(), 0);
        for (const FactId f : t.ops[o].pre) {
          if (initially[f]) continue;
          std::fill(meet.begin(), meet.end(), ~std::uint64_t{0});
          for (const OpId a : adders[f]) {
            const auto& b = before[a];
            const std::size_t ea = t.ops[a].entry.index();
            for (std::size_t i = 0; i < w; ++i) {
              std::uint64_t x = b[i];
              if (i == ea / 64) x |= std::uint64_t{1} << (ea % 64);
              meet[i] &= x;
            }
          }
          for (std::size_t i = 0; i < w; ++i) acc[i] |= meet[i];
        }
        if (acc != before[o]) {
          before[o] = acc;
          changed = true;
        }
      }
    }
    pruned = false;
    for (const OpId o : t.ops.ids()) {
      if (!possible[o]) continue;
      const GroundOp& op = t.ops[o];
      const std::size_t e = op.entry.index();
      bool dead = !t.bag[op.entry].schema->repeatable && ((before[o][e / 64] >> (e % 64)) & 1U);
      for (const FactId f : op.pre) dead = dead || (!initially[f] && adders[f].empty());
      if (dead) {
        possible[o] = 0;
        pruned = true;
      }
    }
  }
  return possible;
}

IdVector<EntryId, Cost> cheapest_steps(const Task& t, const IdVector<OpId, char>& possible) {
  IdVector<EntryId, Cost> fixed(t.bag.size(), kInfinite);
  for (const EntryId e : t.bag.ids())
    for (const OpId o : t.ops_of_entry[e])
      if (possible[o]) fixed[e] = std::min(fixed[e], to_units(own_cost(t, t.ops[o])));
  return fixed;
}

IdVector<EntryId, PlaceId> required_places(const Task& t, const IdVector<OpId, char>& possible) {
  IdVector<EntryId, PlaceId> required(t.bag.size(), PlaceId::none());
  for (const EntryId e : t.bag.ids()) {
    std::optional<PlaceId> req;  // the place every possible grounding is at (none: differ)
    for (const OpId o : t.ops_of_entry[e]) {
      if (!possible[o]) continue;
      const PlaceId at = t.ops[o].at;
      req = (!req || *req == at) ? at : PlaceId::none();
    }
    required[e] = req.value_or(PlaceId::none());
  }
  return required;
}

std::vector<Cost> cheapest_arrivals(const Task& t, const IdVector<OpId, char>& possible) {
  std::vector<Cost> min_in(t.locations.size(), kInfinite);
  for (const EntryId e : t.bag.ids())
    for (const OpId o : t.ops_of_entry[e]) {
      const GroundOp& op = t.ops[o];
      if (!possible[o] || !op.move_to.valid()) continue;
      double best_travel = std::numeric_limits<double>::infinity();
      for (const PlaceId from : t.locations.ids())
        best_travel = std::min(best_travel, t.travel[from][op.move_to]);
      const Cost in = to_units(op.time + best_travel * t.tpd + risk(t, op));
      auto& m = min_in[op.move_to.index()];
      m = std::min(m, in);
    }
  return min_in;
}

IdVector<EntryId, EntryId> required_predecessors(const Task& t,
                                                 const IdVector<OpId, char>& possible) {
  IdVector<EntryId, EntryId> after(t.bag.size(), EntryId::none());
  for (const EntryId e : t.bag.ids()) {
    std::optional<EntryId> common;
    for (const OpId o : t.ops_of_entry[e]) {
      if (!possible[o]) continue;
      const EntryId a = t.ops[o].after;
      common = (!common || *common == a) ? a : EntryId::none();
    }
    if (common && common->valid() && !t.bag[*common].schema->repeatable) after[e] = *common;
  }
  return after;
}

IdVector<EntryId, PlaceId> entry_places(const IdVector<EntryId, PlaceId>& required,
                                        const IdVector<EntryId, EntryId>& after) {
  IdVector<EntryId, PlaceId> places = required;
  for (const EntryId e : required.ids())
    if (!places[e].valid() && after[e].valid()) places[e] = required[after[e]];
  return places;
}

// Floyd-Warshall over the bag's moves.
std::vector<Cost> move_distances(const Task& t) {
  const std::size_t nl = t.locations.size();
  std::vector<Cost> dist(nl * nl, kInfinite);
  for (const GroundOp& op : t.ops) {
    if (!op.move_to.valid()) continue;
    const std::size_t b = op.move_to.index();
    for (const PlaceId from : t.locations.ids()) {
      const std::size_t a = from.index();
      if (a == b) continue;
      const double time = op.time + t.travel[from][op.move_to] * t.tpd;
      dist[a * nl + b] = std::min(dist[a * nl + b], to_units(time + risk(t, op)));
    }
  }
  close_paths(dist, nl);
  return dist;
}

// Floyd-Warshall over the moves' times.
std::vector<Cost> carry_times(const Task& t) {
  const std::size_t nl = t.locations.size();
  std::vector<Cost> carry(nl * nl, kInfinite);
  for (const GroundOp& op : t.ops) {
    if (!op.move_to.valid()) continue;
    const std::size_t b = op.move_to.index();
    for (const PlaceId from : t.locations.ids()) {
      const std::size_t a = from.index();
      if (a == b) continue;
      const double time = op.time + t.travel[from][op.move_to] * t.tpd;
      carry[a * nl + b] = std::min(carry[a * nl + b], units_down(std::max(t.carry, 0.0) * time));
    }
  }
  for (std::size_t a = 0; a < nl; ++a) carry[a * nl + a] = 0;
  close_paths(carry, nl);
  return carry;
}

// A pickup: non-repeatable, every possible grounding deletes an arm it requires and frees
// none. T(L) is off when a repeatable entry frees arms.
ArmUse arm_use(const Task& t, const IdVector<OpId, char>& possible) {
  const std::size_t nb = t.bag.size();
  IdVector<FactId, char> resource(t.facts.size(), 0);
  for (const FactId f : t.resources) resource[f] = 1;
  ArmUse arms;
  arms.pickup.assign(nb, 0);
  arms.frees.assign(nb, 0);
  arms.trips = !t.resources.empty();
  for (const EntryId e : t.bag.ids()) {
    bool all_pickups = false;
    bool first = true;
    for (const OpId o : t.ops_of_entry[e]) {
      if (!possible[o]) continue;
      const GroundOp& op = t.ops[o];
      int adds = 0;
      for (const FactId f : op.add) adds += resource[f];
      bool consumes = false;
      for (const FactId f : op.pre)
        if (resource[f] && std::find(op.del.begin(), op.del.end(), f) != op.del.end())
          consumes = true;
      arms.frees[e] = std::max(arms.frees[e], adds);
      all_pickups = (first || all_pickups) && consumes && adds == 0;
      first = false;
    }
    arms.pickup[e] = static_cast<char>(!t.bag[e].schema->repeatable && all_pickups);
    if (t.bag[e].schema->repeatable && arms.frees[e] > 0) arms.trips = false;
  }
  return arms;
}

// Each carried fact has one drop-off candidate, or is shared by several (then it counts for
// none).
std::vector<Dropoff> dropoffs(const Task& t, const IdVector<OpId, char>& possible,
                              const IdVector<EntryId, PlaceId>& places,
                              const std::vector<Cost>& carry_time) {
  const std::size_t nl = t.locations.size();
  std::vector<Dropoff> out;
  constexpr int kNoOwner = -1, kShared = -2;
  IdVector<FactId, int> owner(t.facts.size(), kNoOwner);  // carried fact -> drop-off candidate
  std::vector<Dropoff> candidates;
  for (const EntryId e : t.bag.ids()) {
    if (t.carry <= 0.0) break;
    if (t.bag[e].schema->repeatable || !places[e].valid()) continue;
    Dropoff d;
    d.entry = e;
    d.at = places[e];
    d.own = kInfinite;
    bool every = true, any = false;
    for (const OpId o : t.ops_of_entry[e]) {
      if (!possible[o]) continue;
      const GroundOp& op = t.ops[o];
      any = true;
      bool carries = false;
      for (const FactId f : op.pre)
        if (t.carried[f]) {
          carries = true;
          if (std::find(d.carried.begin(), d.carried.end(), f) == d.carried.end())
            d.carried.push_back(f);
        }
      every = every && carries;
      d.own = std::min(d.own, units_down(t.carry * op.time));
    }
    if (!any || !every) continue;
    const int id = static_cast<int>(candidates.size());
    for (const FactId f : d.carried) {
      auto& ow = owner[f];
      ow = ow == kNoOwner ? id : kShared;
    }
    candidates.push_back(std::move(d));
  }
  for (auto& d : candidates) {
    bool own_facts = true;
    for (const FactId f : d.carried) own_facts = own_facts && owner[f] >= 0;
    // Only the drop-off deletes its facts.
    for (const OpId o : t.ops.ids()) {
      if (!own_facts) break;
      if (!possible[o] || t.ops[o].entry == d.entry) continue;
      for (const FactId f : t.ops[o].del)
        if (std::find(d.carried.begin(), d.carried.end(), f) != d.carried.end()) own_facts = false;
    }
    if (!own_facts) continue;
    // The pickup: every possible grounding adding a fact of C, at its entry's place.
    Cost from = kInfinite;
    PlaceId pickup_at;  // its one place, none when unknown or several
    bool first_pickup = true;
    for (const OpId o : t.ops.ids()) {
      if (!possible[o]) continue;
      const GroundOp& op = t.ops[o];
      const bool adds = std::any_of(op.add.begin(), op.add.end(), [&](FactId f) {
        return std::find(d.carried.begin(), d.carried.end(), f) != d.carried.end();
      });
      if (!adds) continue;
      const PlaceId p = places[op.entry];
      pickup_at = first_pickup || pickup_at == p ? p : PlaceId::none();
      first_pickup = false;
      from = std::min(from, p.valid() ? carry_time[p.index() * nl + d.at.index()] : Cost{0});
    }
    d.from_pickup = from >= kInfinite ? 0 : from;  // no pickup left: only the held case counts
    d.pickup_at = pickup_at;
    out.push_back(std::move(d));
  }
  return out;
}

int carrying_capacity(const Task& t, const IdVector<OpId, char>& possible,
                      const std::vector<Dropoff>& dropoffs) {
  IdVector<FactId, char> counted(t.facts.size(), 0);
  for (const FactId f : t.resources) counted[f] = 1;
  for (const FactId f : t.facts.ids())
    if (t.carried[f]) counted[f] = 1;
  bool bounded = !dropoffs.empty();
  for (const OpId o : t.ops.ids()) {
    if (!bounded) break;
    if (!possible[o]) continue;
    const GroundOp& op = t.ops[o];
    int added = 0, removed = 0;
    for (const FactId f : op.add) added += counted[f];
    for (const FactId f : op.del)
      if (counted[f] && std::find(op.pre.begin(), op.pre.end(), f) != op.pre.end()) ++removed;
    if (added > removed) bounded = false;
  }
  int capacity = 0;
  if (bounded)
    for (const FactId f : t.initial) capacity += counted[f];
  return capacity;
}

std::vector<Sink> sinks(std::vector<Dropoff>& dropoffs, const std::vector<Cost>& dist,
                        std::size_t places, int capacity) {
  auto leg = [&](std::size_t a, std::size_t b) { return a == b ? 0 : dist[a * places + b]; };
  std::vector<Sink> out;
  for (std::size_t i = 0; i < dropoffs.size() && capacity > 0; ++i) {
    Dropoff& d = dropoffs[i];
    if (!d.pickup_at.valid()) continue;
    const std::size_t at = d.at.index(), from = d.pickup_at.index();
    const Cost there = leg(at, from), back = leg(from, at);
    if (there >= kInfinite || back >= kInfinite) continue;
    d.out = there;
    d.round_trip = there + back;
    auto it = std::find_if(out.begin(), out.end(), [&](const Sink& k) { return k.at == d.at; });
    if (it == out.end()) it = out.insert(out.end(), Sink{d.at, {}});
    it->dropoffs.push_back(i);
  }
  std::erase_if(out, [](const Sink& k) { return k.dropoffs.size() < 2; });
  return out;
}

Depot depot(std::size_t places, const std::vector<Dropoff>& dropoffs, int capacity) {
  Depot out;
  out.at = dropoffs.empty() || capacity <= 0 ? PlaceId::none() : dropoffs.front().pickup_at;
  for (const Dropoff& d : dropoffs)
    if (d.pickup_at != out.at) out.at = PlaceId::none();
  if (!out.at.valid()) return out;
  out.marker.assign(places, 0);
  out.stride.assign(places, 0);
  double states = 1.0;
  std::uint64_t stride = 1;
  for (std::size_t l = 0; l < places; ++l) {
    int owed = 0;
    for (const Dropoff& d : dropoffs) owed += d.at.index() == l ? 1 : 0;
    out.marker[l] = owed + 1;
    out.stride[l] = stride;
    stride *= static_cast<std::uint64_t>(owed + 2);
    states *= owed + 2;
  }
  // The program's states bound its work (the first call may visit most of them: about 50 ms
  // for 8e6, 16 items on 8 shelves); beyond 1e7 the walk or the flow of (2b) stands alone.
  if (capacity <= 0 || states * static_cast<double>(places) * (capacity + 1) > 1e7)
    out.at = PlaceId::none();
  return out;
}

std::vector<Cost> stays(const Task& t) {
  std::vector<Cost> stay(t.locations.size(), kInfinite);
  for (const GroundOp& op : t.ops)
    if (op.move_to.valid()) {
      auto& st = stay[op.move_to.index()];
      st = std::min(st, to_units(own_cost(t, op)));
    }
  return stay;
}

// The walk's program has a state per combination of arrivals owed: 1 per place, or the trips
// its pickups force.
bool walk_fits(const Task& t, const ArmUse& arms, const IdVector<EntryId, PlaceId>& places) {
  const std::size_t nl = t.locations.size();
  std::vector<int> pickups_at(nl, 0);
  for (const EntryId e : t.bag.ids())
    if (arms.pickup[e] && places[e].valid()) ++pickups_at[places[e].index()];
  double product = 1.0;
  const int cap = std::max<int>(1, static_cast<int>(t.resources.size()));
  for (std::size_t l = 0; l < nl; ++l)
    product *= 1.0 + std::max(1, arms.trips ? (pickups_at[l] + cap - 1) / cap : 0);
  return product <= 8192.0;
}

}  // namespace situate::planning
