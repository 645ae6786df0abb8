#include "inference/planning/heuristic.hpp"

#include <algorithm>
#include <utility>

#include "inference/planning/transport.hpp"

namespace situate::planning {

// Every table from its builder (heuristic_tables.hpp), in the order they read one another.
AdmissibleHeuristic::AdmissibleHeuristic(const Task& t, const StateSpace& space)
    : t_(t), space_(space), nf_(t.facts.size()), nl_(t.locations.size()) {
  const IdVector<OpId, char> possible = possible_ops(t_);
  fixed_ = cheapest_steps(t_, possible);
  required_ = required_places(t_, possible);
  min_in_ = cheapest_arrivals(t_, possible);
  after_ = required_predecessors(t_, possible);
  loc_ = entry_places(required_, after_);
  dist_ = move_distances(t_);
  carry_time_ = carry_times(t_);
  ArmUse arms = arm_use(t_, possible);
  dropoffs_ = dropoffs(t_, possible, loc_, carry_time_);
  capacity_ = carrying_capacity(t_, possible, dropoffs_);
  sinks_ = sinks(dropoffs_, dist_, nl_, capacity_);
  Depot d = depot(nl_, dropoffs_, capacity_);
  depot_ = d.at;
  marker_ = std::move(d.marker);
  stride_ = std::move(d.stride);
  stay_ = stays(t_);
  walk_ = walk_fits(t_, arms, loc_);
  trips_ = arms.trips;
  pickup_ = std::move(arms.pickup);
  frees_ = std::move(arms.frees);
  strong_ = t_.carry >= 0.0 && t_.tpd >= 0.0;
  scratch_.digits.assign(nl_, 0);
  scratch_.visits.assign(nl_, 0);
  scratch_.pickups.assign(nl_, 0);
  scratch_.frees_at.assign(nl_, 0);
  scratch_.need.assign(nl_, 0);
}

// AdmissibleHeuristic::evaluate: a lower bound on the cost still to pay from s.
//
// A step's cost is round(base + carrying): base = time + risk_weight * -ln(success) (a move's
// time includes its travel), carrying = carry_weight * time per carried fact true before the
// step (carry_weight >= 0, as the domain requires). h adds lower bounds on disjoint parts of
// the steps still to come, each rounded down or to a single step's own rounded base, so that
// their sum never exceeds the sum of the steps' rounded costs (round(x) + floor(y) <=
// round(x + y)).
//
// Possible groundings. A grounding o of an entry needs its preconditions; a precondition
// not true at the start must first be added by some grounding a, so every entry that must be
// used before every such a (and a's own entry) must be used before o: before(o), the least
// fixpoint of that rule (sound by induction over the plan's steps). A grounding of a
// non-repeatable entry e with e in before(o) can never be done (e is done once): search(I)
// on the shelf where release(I, shelf) would put I. The terms below look only at the
// possible groundings; the search itself is unchanged (it never meets the others).
//
//  (1) Every unused non-move entry must still be done once; each of its possible groundings
//      has base at least `fixed_`, and these steps are distinct from one another and from
//      moves.
//  (2) Moves: the larger of (2a) and the largest of (2b), (2c) (at depot_tour) and (2d) (at
//      sink_trips).
//  (2a) Every location L in R(s) must still be entered by a move: the unused moves' own
//      destinations, and the places where an unused entry can only be done (`required_`),
//      other than where the robot is. A move enters one location, so distinct L need
//      distinct moves, each costing at least min_in_(L) (the cheapest move into L).
//  (2b) A transportation bound over visits. n(L) is a number of moves into L (from another
//      place) the rest of any plan makes: 1 for L in R(s) other than the robot's place, and at
//      least the trips T(L) that capacity forces (below). Write the plan's moves between
//      distinct places as a walk from the robot's place r; drop the visits beyond n(L)
//      (shortcutting x -> L -> y to x -> y never costs more under d, the shortest-path
//      cost over the bag's moves, whose diagonal d(x,x) is the cheapest round trip). What
//      is left is a flow: every place L supplies n(L) + [L = r] departures and demands n(L)
//      arrivals, the walk's end takes one departure at no cost. The cheapest such flow
//      (min-cost flow, cached by (r, n)) is at most the moves' base costs.
//      T(L), trips: the arms are resources, the facts free(A) (R); a pickup is an entry every
//      possible grounding of which deletes a fact of R it requires and adds none; a
//      grounding "frees" as many as it adds. During one stay at L the pickups done are at
//      most the free arms on arrival (<= |R|) plus what is freed there, so with K(L) unused
//      pickups that can only happen at L (`loc_`: their place, or their immediately_after
//      entry's place), F(L) the most the unused entries at L can free and F(?) the most
//      those of unknown place can: K(L) <= [r = L] * free(s) + T(L) * |R| + F(L) + F(?).
//      (Off when a repeatable entry frees arms.) When the demands are few (walk_), the
//      cheapest walk itself replaces the flow (at solve_walk). A move to r still owed is
//      either done where the robot is (its own cost, stay_) or is an arrival at r: the
//      smaller of the two bounds.
//  (3) Carrying: a drop-off is an unused entry at a known place D every possible grounding
//      of which requires a carried fact of its own set C (holding(_, I)), C disjoint from
//      every other drop-off's, and only the drop-off deletes facts of C. If a fact of C is
//      true now it stays true until the drop-off, whose own step carries it: carry x (the
//      shortest move time from r to D + its time). If none is, some grounding adding a fact
//      of C (the pickup, at its place P) comes first and the fact is carried from P to D.
//      Per carried fact and step, only one drop-off counts it.
//  (4) Dead ends get infinity: an unused entry that may only come right after a
//      non-repeatable entry already done (and not done last) can never be done, nor one
//      with no possible grounding, nor a needed place no move reaches.
// So h = (1) + max((2a), max((2b), (2c), (2d)) + (3) - slack) is admissible (the slack of a few
// micro-units absorbs floating point). It is consistent (a maximum of consistent bounds
// is, and (2c)'s argument is at depot_tour): a step at the robot's place lowers (1) by at
// most its base, leaves n and T unchanged (a pickup takes one from K(L) and one free arm;
// a drop-off at L frees what F(L) had counted), and lowers (3) only by its own carrying; a
// move a -> b satisfies one arrival at b (T(b) drops by at most one: free(s) <= |R|), so
// the flow before is at most d(a, b) plus the flow after (n only grows elsewhere, and the
// flow's cost grows with n under d's triangle inequality); (3) drops by at most the
// move's time x carry_weight per carried fact (triangle inequality of the move times).
// tests/inference/planning_heuristic_test.cpp checks g + h along every explored edge.
// Consistent, so A* with the closed list returns an optimal plan, and anytime's
// Search::lower_bound reasoning holds (inference/planning/search.hpp) (it needs admissibility
// only).
Cost AdmissibleHeuristic::evaluate(const State& s) const {
  Cost fixed = 0;
  std::vector<char>& need = scratch_.need;  // reset here (the core is single-threaded)
  std::fill(need.begin(), need.end(), 0);
  for (const EntryId e : t_.bag.ids()) {
    if (space_.used(s, e)) continue;
    if (t_.bag[e].is_move) {
      for (const OpId o : t_.ops_of_entry[e]) need[t_.ops[o].move_to.index()] = 1;
      continue;
    }
    // A dead end: the entry may only come right after `after` (grasp right after search),
    // which was done, cannot be done again, and was not the last step. No plan below s
    // exists, so infinity keeps h admissible (and A* drops s).
    const EntryId after = after_[e];
    if (after.valid() && s.last != after && space_.used(s, after)) return kInfinite;
    if (fixed_[e] >= kInfinite) return kInfinite;
    fixed += fixed_[e];
    if (required_[e].valid() && required_[e] != s.robot) need[required_[e].index()] = 1;
  }
  Cost entries = 0;  // (2a)
  for (std::size_t l = 0; l < need.size(); ++l) {
    if (!need[l]) continue;
    if (min_in_[l] >= kInfinite) return kInfinite;
    entries += min_in_[l];
  }
  if (!strong_ || !s.robot.valid()) return fixed + entries;
  const std::size_t r = s.robot.index();

  // (2b): arrivals owed per place.
  std::vector<int>& n = scratch_.visits;
  std::fill(n.begin(), n.end(), 0);
  bool stay_owed = false;  // a move to where the robot is, still owed
  for (const EntryId e : t_.bag.ids()) {
    if (space_.used(s, e)) continue;
    if (t_.bag[e].is_move) {
      for (const OpId o : t_.ops_of_entry[e]) {
        const std::size_t to = t_.ops[o].move_to.index();
        if (to != r)
          n[to] = 1;
        else
          stay_owed = true;
      }
    } else if (required_[e].valid() && required_[e].index() != r) {
      n[required_[e].index()] = 1;
    }
  }
  if (trips_) {
    std::vector<int>& k = scratch_.pickups;
    std::vector<int>& f = scratch_.frees_at;
    std::fill(k.begin(), k.end(), 0);
    std::fill(f.begin(), f.end(), 0);
    int f_anywhere = 0;
    for (const EntryId e : t_.bag.ids()) {
      if (t_.bag[e].schema->repeatable || space_.used(s, e)) continue;
      if (pickup_[e] && loc_[e].valid()) ++k[loc_[e].index()];
      if (frees_[e] > 0) (loc_[e].valid() ? f[loc_[e].index()] : f_anywhere) += frees_[e];
    }
    int free_now = 0;
    for (const FactId a : t_.resources)
      if (StateSpace::holds(s, a)) ++free_now;
    const int cap = static_cast<int>(t_.resources.size());
    for (std::size_t l = 0; l < n.size(); ++l) {
      const int left = k[l] - f[l] - f_anywhere - (l == r ? free_now : 0);
      if (left > 0) n[l] = std::max(n[l], (left + cap - 1) / cap);
    }
  }
  Cost moves = transport(r, n);
  if (stay_owed && n[r] == 0) {
    // The owed move to r is done where the robot is (its own cost), or it is an arrival at r.
    const Cost stay = moves >= kInfinite ? kInfinite : moves + stay_[r];
    n[r] = 1;
    moves = std::min(stay, transport(r, n));
    n[r] = 0;
  }
  if (moves >= kInfinite) return kInfinite;
  if (depot_.valid()) {
    const Cost tour = depot_tour(s, r, n);
    if (tour >= kInfinite) return kInfinite;
    moves = std::max(moves, tour);
  }
  if (!sinks_.empty()) moves = std::max(moves, sink_trips(s, r));

  // (3) carrying.
  Cost carrying = 0;
  for (const Dropoff& d : dropoffs_) {
    if (space_.used(s, d.entry)) continue;
    bool held = false;
    for (const FactId c : d.carried) held = held || StateSpace::holds(s, c);
    const Cost way = held ? carry_time_[r * nl_ + d.at.index()] : d.from_pickup;
    if (way >= kInfinite) return kInfinite;
    carrying += d.own + way;
  }
  return fixed + std::max(entries, moves + carrying - kSlack);
}

// The heuristic's caches (bounded: each is cleared when full), counted in the searches' memory.
std::size_t AdmissibleHeuristic::memory_bytes() const {
  return transport_cache_.memory_bytes() + tour_memo_.memory_bytes() +
         scratch_.walk.capacity() * sizeof(Cost);
}

// The bound (2b) for (r, n): the walk or the flow (inference/planning/transport.hpp), cached.
Cost AdmissibleHeuristic::transport(std::size_t r, const std::vector<int>& n) const {
  std::string& key = scratch_.key;
  key.clear();
  key.push_back(static_cast<char>(r & 0xff));
  key.push_back(static_cast<char>(r >> 8));
  bool any = false;
  for (int v : n) {
    any = any || v > 0;
    key.push_back(static_cast<char>(v & 0xff));
    key.push_back(static_cast<char>(v >> 8));
  }
  if (!any) return 0;
  if (const Cost* c = transport_cache_.find(key)) return *c;
  const Cost c =
      walk_ ? cheapest_walk(dist_, nl_, r, n, scratch_.walk) : min_cost_transport(dist_, nl_, r, n);
  transport_cache_.insert(key, c);
  return c;
}

// (2c) One depot P (every drop-off's pickup happens at P, as restocking's at the warehouse)
// and a capacity M (below): a walk that delivers. Each place owes its unused drop-offs (held
// or not) or, when it owes none, the arrival n(L) asks for; the robot carries at most M
// items, so after leaving P it delivers at most M before it is back at P (not at P, at most
// what it holds now). A dynamic program over (owed per place, place, deliveries left before
// P), over d, memoised for the whole search: a relaxation of every plan's moves (which items
// are in hand is forgotten), so at most their base costs. Consistent: a pickup leaves it
// unchanged (the delivery stays owed; at P the load is M either way), a drop-off is one of
// its own deliveries, a move a -> b is one of its moves or shortcut under d.
// M: every possible grounding adds no more carried-or-free facts than it deletes among its
// preconditions, so their number never grows from the start's; each carried item is one.
Cost AdmissibleHeuristic::depot_tour(const State& s, std::size_t r,
                                     const std::vector<int>& n) const {
  std::vector<int>& dg = scratch_.digits;
  std::fill(dg.begin(), dg.end(), 0);
  int held = 0;
  for (const Dropoff& d : dropoffs_) {
    if (space_.used(s, d.entry)) continue;
    ++dg[d.at.index()];
    for (const FactId c : d.carried)
      if (StateSpace::holds(s, c)) {
        ++held;
        break;
      }
  }
  std::uint64_t code = 0;
  for (std::size_t l = 0; l < nl_; ++l) {
    if (dg[l] == 0 && n[l] > 0) dg[l] = marker_[l];
    code += static_cast<std::uint64_t>(dg[l]) * stride_[l];
  }
  const int load = r == depot_.index() ? capacity_ : std::min(held, capacity_);
  if (dg[r] == 0 || dg[r] == marker_[r]) return tour(dg, code, r, load);
  // Deliveries where the robot is need no move.
  Cost best = kInfinite;
  const int here = dg[r];
  for (int k = 0; k <= std::min(here, load); ++k) {
    dg[r] = here - k;
    best = std::min(best, tour(dg, code - static_cast<std::uint64_t>(k) * stride_[r], r, load - k));
  }
  dg[r] = here;
  return best;
}

// (2d) One sink D (a place where several drop-offs are done, each of whose facts is added only
// at its pickup's place P): trips, the capacitated vehicle routing bound around D (after
// Haimovich and Rinnooy Kan's radial bound). Cut the rest of the plan's walk at its arrivals at
// D: a first leg from r to D, then trips D -> ... -> D. A fact of a drop-off at D, once added
// at P, holds until that drop-off, so the items picked up in one trip (for D) are all held
// when it reaches D: at most M of them, and with the H items for D held now, at most M - H in
// the first leg. A trip through P costs at least d(D, P) + d(P, D) (the triangle inequality of
// d), so at least the average of that over its pickups, at most M of them: the trips cost at
// least 1/M of the sum, over the pickups still to do, of their round trips. A pickup on the
// first leg saves d(D, P) - d(r, P) of its round trip (r to P, then P to D), and the first leg,
// when the robot holds items for D, costs at least d(r, D) for each: so the moves cost at
// least (sum of round trips - the M - H largest savings + H d(r, D)) / M, rounded down; d(x, x)
// counts 0 here. Consistent: a move r -> r' changes each of the at most M savings and held
// terms by at most d(r, r') (the triangle inequality again), so the bound by at most the
// move's base; a pickup for D at P trades its round trip less its saving (d(P, D)) for a held
// term of the same d(P, D), and the M - H largest savings can only shrink with one fewer
// place; a drop-off at D ends a held term worth d(D, D) = 0; other steps change nothing.
// Each sink's bound holds alone: the largest counts.
Cost AdmissibleHeuristic::sink_trips(const State& s, std::size_t r) const {
  Cost best = 0;
  std::vector<Cost>& savings = scratch_.savings;
  for (const Sink& k : sinks_) {
    const std::size_t at = k.at.index();
    savings.clear();
    Cost trips = 0;
    int held = 0;
    for (const std::size_t i : k.dropoffs) {
      const Dropoff& d = dropoffs_[i];
      if (space_.used(s, d.entry)) continue;
      bool holds = false;
      for (const FactId c : d.carried) holds = holds || StateSpace::holds(s, c);
      if (holds) {
        ++held;
        continue;
      }
      trips += d.round_trip;
      const Cost there = leg(r, d.pickup_at.index());
      if (there < d.out) savings.push_back(d.out - there);
    }
    if (trips == 0 && held == 0) continue;
    const Cost to_sink = leg(r, at);
    if (held > 0 && to_sink >= kInfinite) return kInfinite;
    const std::size_t first = static_cast<std::size_t>(std::max(0, capacity_ - held));
    if (savings.size() > first) {
      std::nth_element(savings.begin(), savings.begin() + static_cast<std::ptrdiff_t>(first),
                       savings.end(), std::greater<>());
      savings.resize(first);
    }
    for (const Cost v : savings) trips -= v;
    trips += static_cast<Cost>(held) * to_sink;
    best = std::max(best, trips / capacity_);
  }
  return best;
}

Cost AdmissibleHeuristic::tour(std::vector<int>& dg, std::uint64_t code, std::size_t cur,
                               int load) const {
  if (code == 0) return 0;
  const std::uint64_t key = (code * nl_ + cur) * static_cast<std::uint64_t>(capacity_ + 1) +
                            static_cast<std::uint64_t>(load);
  const std::string_view memo_key = key_bytes(key);
  if (const Cost* c = tour_memo_.find(memo_key)) return *c;
  Cost best = kInfinite;
  for (std::size_t x = 0; x < nl_; ++x) {
    const int dig = dg[x];
    const bool depot = x == depot_.index();
    if (dig == 0 && !(depot && load < capacity_)) continue;
    const Cost d = dist_[cur * nl_ + x];
    if (d >= kInfinite || d >= best) continue;
    const int arrive = depot ? capacity_ : load;
    if (dig == marker_[x]) {  // an arrival only
      dg[x] = 0;
      const Cost rest = tour(dg, code - static_cast<std::uint64_t>(dig) * stride_[x], x, arrive);
      dg[x] = dig;
      if (rest < kInfinite) best = std::min(best, d + rest);
      continue;
    }
    for (int k = (depot && load < capacity_) ? 0 : 1; k <= std::min(dig, arrive); ++k) {
      dg[x] = dig - k;
      const Cost rest = tour(dg, code - static_cast<std::uint64_t>(k) * stride_[x], x, arrive - k);
      dg[x] = dig;
      if (rest < kInfinite) best = std::min(best, d + rest);
    }
  }
  tour_memo_.insert(memo_key, best);
  return best;
}

}  // namespace situate::planning
