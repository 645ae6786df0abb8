#include "inference/planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace situate {

std::optional<SearchAlgorithm> parse_algorithm(std::string_view n) {
  if (n == "bfs") return SearchAlgorithm::kBfs;
  if (n == "dfs") return SearchAlgorithm::kDfs;
  if (n == "astar" || n == "a*") return SearchAlgorithm::kAstar;
  if (n == "exhaustive") return SearchAlgorithm::kExhaustive;
  if (n == "permutations") return SearchAlgorithm::kPermutations;
  if (n == "anytime") return SearchAlgorithm::kAnytime;
  return std::nullopt;
}

std::string to_string(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::kBfs: return "bfs";
    case SearchAlgorithm::kDfs: return "dfs";
    case SearchAlgorithm::kAstar: return "astar";
    case SearchAlgorithm::kExhaustive: return "exhaustive";
    case SearchAlgorithm::kPermutations: return "permutations";
    case SearchAlgorithm::kAnytime: return "anytime";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
using Cost = std::int64_t;  // micro-units: equal plans tie exactly
constexpr double kUnits = 1e6;
constexpr Cost kInfinite = std::numeric_limits<Cost>::max() / 4;

Cost to_units(double c) { return static_cast<Cost>(std::llround(c * kUnits)); }

// ---- the grounded planning task --------------------------------------------------------

struct BagEntry {
  Term term;
  std::string label;
  const PrimitiveSchema* schema = nullptr;
  bool is_move = false;
};

struct GroundOp {
  int entry = -1;
  std::vector<int> pre, pre_not, add, del;
  int at = -1;        // location index the robot must be at, or -1
  int move_to = -1;   // location index a move goes to, or -1
  int after = -1;     // bag entry that must come right before, -1 none, -2 impossible
  double success = 1.0, time = 0.0, reward = 0.0;
};

struct Task {
  std::vector<BagEntry> bag;
  std::vector<GroundOp> ops;
  std::vector<std::vector<int>> ops_of_entry;
  std::vector<Term> facts;  // the fact universe
  std::vector<int> initial;
  std::vector<std::string> locations;
  std::vector<std::vector<double>> travel;  // [from][to]
  std::vector<bool> carried;                // facts that count as carried
  std::vector<int> resources;               // free(A) for each arm A: what a pickup consumes
  int robot = -1;
  double risk = 0.0, tpd = 1.0, carry = 0.0;
};

double eval_value(const Domain& d, const ValueSpec& v, const Bindings& b) { return value_of(d, v, b); }

Bindings bind_params(const std::vector<std::string>& params, const Term& t) {
  Bindings b;
  for (std::size_t i = 0; i < params.size() && i < t.args.size(); ++i) b.bind(params[i], t.args[i]);
  return b;
}

std::string label_of(const PrimitiveSchema& s, const Term& t) {
  const Bindings b = bind_params(s.params, t);
  Term l(s.name);
  for (const auto& p : s.label)
    if (const Term* v = b.find(p)) l.args.push_back(*v);
  return l.str();
}

class Grounder {
 public:
  Grounder(const Domain& d, Task& t) : d_(d), t_(t) {}

  int fact_id(const Term& f) {
    auto [it, inserted] = ids_.try_emplace(f, static_cast<int>(t_.facts.size()));
    if (inserted) t_.facts.push_back(f);
    return it->second;
  }

  int find_fact(const Term& f) const {
    auto it = ids_.find(f);
    return it == ids_.end() ? -1 : it->second;
  }

  int location_id(const std::string& l) const {
    for (std::size_t i = 0; i < t_.locations.size(); ++i)
      if (t_.locations[i] == l) return static_cast<int>(i);
    return -1;
  }

  std::string ground(const FactBase& initial) {
    for (const auto& l : d_.locations) t_.locations.push_back(l.id);
    const std::size_t n = t_.locations.size();
    t_.travel.assign(n, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) t_.travel[i][j] = d_.travel(t_.locations[i], t_.locations[j]);

    // Relaxed reachability: bind each entry's preconditions over every fact that could hold.
    FactBase reach = initial;
    std::vector<std::vector<Bindings>> bindings(t_.bag.size());
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t e = 0; e < t_.bag.size(); ++e) {
        const BagEntry& be = t_.bag[e];
        const Bindings base = bind_params(be.schema->params, be.term);
        for (const auto& s : reach.all_solutions(be.schema->pre, {}, base)) {
          auto same = [&](const Bindings& x) { return x.items() == s.items(); };
          if (std::any_of(bindings[e].begin(), bindings[e].end(), same)) continue;
          bindings[e].push_back(s);
          changed = true;
          for (const auto& a : be.schema->add) {
            Term f = substitute(a, s);
            if (!f.is_ground()) return "primitive " + be.term.str() + ": effect " + f.str() + " is not ground";
            if (!reach.contains(f)) reach.add(std::move(f));
          }
        }
      }
    }
    for (const auto& f : reach.facts()) fact_id(f);
    for (const auto& f : initial.facts()) t_.initial.push_back(fact_id(f));
    std::sort(t_.initial.begin(), t_.initial.end());

    t_.ops_of_entry.assign(t_.bag.size(), {});
    for (std::size_t e = 0; e < t_.bag.size(); ++e) {
      for (const auto& s : bindings[e]) {
        GroundOp op = make_op(static_cast<int>(e), s, reach);
        if (op.after == -2) continue;
        t_.ops_of_entry[e].push_back(static_cast<int>(t_.ops.size()));
        t_.ops.push_back(std::move(op));
      }
      if (t_.ops_of_entry[e].empty())
        return "primitive " + t_.bag[e].term.str() + " can never be done: its preconditions cannot hold";
    }
    t_.carried.assign(t_.facts.size(), false);
    for (std::size_t i = 0; i < t_.facts.size(); ++i)
      t_.carried[i] = t_.facts[i].functor == d_.planning.carry_fact;
    return {};
  }

 private:
  void expand_pattern(const Term& p, const Bindings& s, const FactBase& reach, std::vector<int>& out) {
    const Term g = substitute(p, s);
    if (g.is_ground()) {
      if (auto it = ids_.find(g); it != ids_.end()) out.push_back(it->second);
      return;
    }
    for (const auto& f : reach.facts()) {
      Bindings b;
      if (match(g, f, b)) out.push_back(ids_.at(f));
    }
  }

  GroundOp make_op(int e, const Bindings& s, const FactBase& reach) {
    const BagEntry& be = t_.bag[static_cast<std::size_t>(e)];
    const PrimitiveSchema& ps = *be.schema;
    GroundOp op;
    op.entry = e;
    for (const auto& p : ps.pre) op.pre.push_back(fact_id(substitute(p, s)));
    for (const auto& p : ps.pre_not) expand_pattern(p, s, reach, op.pre_not);
    for (const auto& p : ps.add) op.add.push_back(fact_id(substitute(p, s)));
    for (const auto& p : ps.del) expand_pattern(p, s, reach, op.del);
    auto location_of = [&](const std::string& var) {
      const Term* v = s.find(var);
      return v ? location_id(v->str()) : -1;
    };
    if (ps.at) {
      op.at = location_of(*ps.at);
      if (op.at < 0) op.after = -2;
    }
    if (ps.moves_robot_to) {
      op.move_to = location_of(*ps.moves_robot_to);
      if (op.move_to < 0) op.after = -2;
    }
    if (ps.immediately_after && op.after != -2) {
      const Term want = substitute(*ps.immediately_after, s);
      op.after = -2;
      for (std::size_t i = 0; i < t_.bag.size(); ++i) {
        Bindings b;
        if (match(want, t_.bag[i].term, b)) op.after = static_cast<int>(i);
      }
    }
    op.success = eval_value(d_, ps.success, s);
    op.time = eval_value(d_, ps.time, s);
    op.reward = eval_value(d_, ps.reward, s);
    return op;
  }

  const Domain& d_;
  Task& t_;
  std::map<Term, int> ids_;
};

// ---- search states ---------------------------------------------------------------------

struct State {
  std::vector<std::uint64_t> bits;  // facts, then used bag entries
  int robot = -1;
  int last = -1;  // bag entry done last
  friend bool operator==(const State&, const State&) = default;
};

struct StateHash {
  std::size_t operator()(const State& s) const noexcept {
    std::uint64_t h = 1469598103934665603ULL;
    for (auto w : s.bits) h = (h ^ w) * 1099511628211ULL;
    h = (h ^ static_cast<std::uint64_t>(s.robot + 7)) * 1099511628211ULL;
    h = (h ^ static_cast<std::uint64_t>(s.last + 11)) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
};

class Space {
 public:
  explicit Space(const Task& t) : t_(t), nf_(t.facts.size()) {
    words_ = (nf_ + t.bag.size() + 63) / 64;
    precompute_heuristic();
    // Tables for the inner loop (it ran string compares and a scan of every fact per step).
    for (std::size_t f = 0; f < nf_; ++f)
      if (t.carried[f]) carried_.push_back(f);
    const std::size_t nb = t.bag.size();
    blocked_.assign(nb * nb, 0);
    for (std::size_t e = 0; e < nb; ++e)
      for (std::size_t prev = 0; prev < nb; ++prev)
        for (const auto& n : t.bag[e].schema->not_after)
          if (n == t.bag[prev].schema->name) blocked_[e * nb + prev] = 1;
    need_.assign(t.locations.size(), 0);
  }

  State initial() const {
    State s;
    s.bits.assign(words_, 0);
    for (int f : t_.initial) set(s, static_cast<std::size_t>(f));
    s.robot = t_.robot;
    return s;
  }

  bool used(const State& s, int e) const { return test(s, nf_ + static_cast<std::size_t>(e)); }

  bool applicable(const State& s, const GroundOp& op) const {
    const BagEntry& be = t_.bag[static_cast<std::size_t>(op.entry)];
    if (!be.schema->repeatable && used(s, op.entry)) return false;
    if (op.at >= 0 && op.at != s.robot) return false;
    if (op.after >= 0 && s.last != op.after) return false;
    if (s.last >= 0 && blocked_[static_cast<std::size_t>(op.entry) * t_.bag.size() + static_cast<std::size_t>(s.last)])
      return false;
    for (int f : op.pre)
      if (!test(s, static_cast<std::size_t>(f))) return false;
    for (int f : op.pre_not)
      if (test(s, static_cast<std::size_t>(f))) return false;
    return true;
  }

  // The step's cost and time in state s (moves add travel; carried facts add to the cost).
  std::pair<Cost, double> cost(const State& s, const GroundOp& op) const {
    double time = op.time;
    if (op.move_to >= 0 && s.robot >= 0)
      time += t_.travel[static_cast<std::size_t>(s.robot)][static_cast<std::size_t>(op.move_to)] * t_.tpd;
    double c = time + t_.risk * -std::log(std::max(op.success, 1e-12));
    if (t_.carry > 0.0) {
      int held = 0;
      for (const std::size_t f : carried_)
        if (test(s, f)) ++held;
      c += t_.carry * held * time;
    }
    return {to_units(c), time};
  }

  State apply(const State& s, const GroundOp& op) const {
    State n = s;
    for (int f : op.del) clear(n, static_cast<std::size_t>(f));
    for (int f : op.add) set(n, static_cast<std::size_t>(f));
    set(n, nf_ + static_cast<std::size_t>(op.entry));
    if (op.move_to >= 0) n.robot = op.move_to;
    n.last = op.entry;
    return n;
  }

  bool goal(const State& s) const {
    for (std::size_t e = 0; e < t_.bag.size(); ++e)
      if (!used(s, static_cast<int>(e))) return false;
    return true;
  }

  // admissible_heuristic: a lower bound on the cost still to pay from s.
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
  //  (2) Moves: the larger of (2a) and the largest of (2b) and (2c) (at depot_tour).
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
  // So h = (1) + max((2a), max((2b), (2c)) + (3) - slack) is admissible (the slack of a few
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
  // Search::lower_bound reasoning holds (it needs admissibility only).
  Cost heuristic(const State& s) const {
    Cost fixed = 0;
    std::vector<char>& need = need_;  // scratch, reset below (the core is single-threaded)
    std::fill(need.begin(), need.end(), 0);
    for (std::size_t e = 0; e < t_.bag.size(); ++e) {
      if (used(s, static_cast<int>(e))) continue;
      if (t_.bag[e].is_move) {
        for (int o : t_.ops_of_entry[e]) need[static_cast<std::size_t>(t_.ops[static_cast<std::size_t>(o)].move_to)] = 1;
        continue;
      }
      // A dead end: the entry may only come right after `after` (grasp right after search),
      // which was done, cannot be done again, and was not the last step. No plan below s
      // exists, so infinity keeps h admissible (and A* drops s).
      const int after = after_[e];
      if (after >= 0 && s.last != after && used(s, after)) return kInfinite;
      if (fixed_[e] >= kInfinite) return kInfinite;
      fixed += fixed_[e];
      if (required_[e] >= 0 && required_[e] != s.robot) need[static_cast<std::size_t>(required_[e])] = 1;
    }
    Cost entries = 0;  // (2a)
    for (std::size_t l = 0; l < need.size(); ++l) {
      if (!need[l]) continue;
      if (min_in_[l] >= kInfinite) return kInfinite;
      entries += min_in_[l];
    }
    if (!strong_ || s.robot < 0) return fixed + entries;
    const auto r = static_cast<std::size_t>(s.robot);

    // (2b): arrivals owed per place.
    std::vector<int>& n = visits_;
    std::fill(n.begin(), n.end(), 0);
    bool stay_owed = false;  // a move to where the robot is, still owed
    for (std::size_t e = 0; e < t_.bag.size(); ++e) {
      if (used(s, static_cast<int>(e))) continue;
      if (t_.bag[e].is_move) {
        for (int o : t_.ops_of_entry[e]) {
          const auto to = static_cast<std::size_t>(t_.ops[static_cast<std::size_t>(o)].move_to);
          if (to != r) n[to] = 1;
          else stay_owed = true;
        }
      } else if (required_[e] >= 0 && static_cast<std::size_t>(required_[e]) != r) {
        n[static_cast<std::size_t>(required_[e])] = 1;
      }
    }
    if (trips_) {
      std::vector<int>& k = pickups_;
      std::vector<int>& f = frees_at_;
      std::fill(k.begin(), k.end(), 0);
      std::fill(f.begin(), f.end(), 0);
      int f_anywhere = 0;
      for (std::size_t e = 0; e < t_.bag.size(); ++e) {
        if (t_.bag[e].schema->repeatable || used(s, static_cast<int>(e))) continue;
        if (pickup_[e] && loc_[e] >= 0) ++k[static_cast<std::size_t>(loc_[e])];
        if (frees_[e] > 0) (loc_[e] >= 0 ? f[static_cast<std::size_t>(loc_[e])] : f_anywhere) += frees_[e];
      }
      int free_now = 0;
      for (int a : t_.resources)
        if (test(s, static_cast<std::size_t>(a))) ++free_now;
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
    if (depot_ >= 0) {
      const Cost tour = depot_tour(s, r, n);
      if (tour >= kInfinite) return kInfinite;
      moves = std::max(moves, tour);
    }

    // (3) carrying.
    Cost carrying = 0;
    for (const Dropoff& d : dropoffs_) {
      if (used(s, d.entry)) continue;
      bool held = false;
      for (int c : d.carried) held = held || test(s, static_cast<std::size_t>(c));
      const Cost way = held ? carry_time_[r * nl_ + static_cast<std::size_t>(d.at)] : d.from_pickup;
      if (way >= kInfinite) return kInfinite;
      carrying += d.own + way;
    }
    return fixed + std::max(entries, moves + carrying - kSlack);
  }

  std::size_t state_bytes() const { return sizeof(State) + words_ * sizeof(std::uint64_t); }

  // The heuristic's caches (bounded: each is cleared when full), counted in the searches' memory.
  std::size_t heuristic_bytes() const {
    constexpr std::size_t kNode = 2 * sizeof(void*);  // an unordered_map node's links, roughly
    return transport_cache_.size() * (sizeof(std::string) + 2 * (nl_ + 1) + sizeof(Cost) + kNode) +
           transport_cache_.bucket_count() * sizeof(void*) +
           tour_memo_.size() * (sizeof(std::uint64_t) + sizeof(Cost) + kNode) + tour_memo_.bucket_count() * sizeof(void*) +
           walk_scratch_.capacity() * sizeof(Cost);
  }

 private:
  static constexpr Cost kSlack = 16;  // micro-units, see heuristic

  struct Dropoff {
    int entry = -1;
    int at = -1;                // its place D
    std::vector<int> carried;   // its facts C
    Cost own = 0;               // carry x its cheapest time, rounded down
    Cost from_pickup = 0;       // carry x the shortest move time from a pickup's place to D
    int pickup_at = -1;         // the pickups' one place, or -1
  };

  static Cost units_down(double c) { return static_cast<Cost>(std::floor(c * kUnits)); }

  // The cheapest flow of (2b): departures from every place L (n(L), one more from r) to
  // arrivals (n(L)) or to the walk's end, over d. Successive shortest paths (Bellman-Ford on the
  // residual graph: at most 2 + 2 * places + 1 nodes); cached by (r, n).
  Cost transport(std::size_t r, const std::vector<int>& n) const {
    std::string& key = key_;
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
    if (auto it = transport_cache_.find(key); it != transport_cache_.end()) return it->second;
    if (transport_cache_.size() >= (std::size_t{1} << 18)) transport_cache_.clear();
    const Cost c = walk_ ? solve_walk(r, n) : solve_transport(r, n);
    transport_cache_.emplace(key, c);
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
  Cost depot_tour(const State& s, std::size_t r, const std::vector<int>& n) const {
    std::vector<int>& dg = digits_;
    std::fill(dg.begin(), dg.end(), 0);
    int held = 0;
    for (const Dropoff& d : dropoffs_) {
      if (used(s, d.entry)) continue;
      ++dg[static_cast<std::size_t>(d.at)];
      for (int c : d.carried)
        if (test(s, static_cast<std::size_t>(c))) {
          ++held;
          break;
        }
    }
    std::uint64_t code = 0;
    for (std::size_t l = 0; l < nl_; ++l) {
      if (dg[l] == 0 && n[l] > 0) dg[l] = marker_[l];
      code += static_cast<std::uint64_t>(dg[l]) * stride_[l];
    }
    const int load = r == static_cast<std::size_t>(depot_) ? capacity_ : std::min(held, capacity_);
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

  Cost tour(std::vector<int>& dg, std::uint64_t code, std::size_t cur, int load) const {
    if (code == 0) return 0;
    const std::uint64_t key = (code * nl_ + cur) * static_cast<std::uint64_t>(capacity_ + 1) + static_cast<std::uint64_t>(load);
    if (auto it = tour_memo_.find(key); it != tour_memo_.end()) return it->second;
    Cost best = kInfinite;
    for (std::size_t x = 0; x < nl_; ++x) {
      const int dig = dg[x];
      const bool depot = x == static_cast<std::size_t>(depot_);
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
    if (tour_memo_.size() >= (std::size_t{1} << 20)) tour_memo_.clear();
    tour_memo_.emplace(key, best);
    return best;
  }

  // The cheapest walk itself when its demands are few (walk_): a dynamic program over (the
  // arrivals still owed, where the robot is), over d. At least the flow (a walk is a flow), and
  // without its subtours among the shelves. Whether it is used depends only on the task (the
  // most arrivals any state can owe), so h stays consistent.
  Cost solve_walk(std::size_t r, const std::vector<int>& n) const {
    std::vector<std::size_t> places, stride;
    std::size_t states = 1;
    for (std::size_t l = 0; l < nl_; ++l)
      if (n[l] > 0) {
        places.push_back(l);
        stride.push_back(states);
        states *= static_cast<std::size_t>(n[l] + 1);
      }
    const std::size_t np = places.size(), width = np + 1;
    std::vector<Cost>& best = walk_scratch_;  // [owed * width + c]: c < np a place, np: r
    best.assign(states * width, kInfinite);
    for (std::size_t c = 0; c < width; ++c) best[c] = 0;
    for (std::size_t owed = 1; owed < states; ++owed)
      for (std::size_t c = 0; c < width; ++c) {
        const std::size_t from = c == np ? r : places[c];
        Cost b = kInfinite;
        for (std::size_t j = 0; j < np; ++j) {
          const std::size_t digit = (owed / stride[j]) % static_cast<std::size_t>(n[places[j]] + 1);
          if (digit == 0) continue;
          const Cost d = dist_[from * nl_ + places[j]];
          const Cost rest = best[(owed - stride[j]) * width + j];
          if (d < kInfinite && rest < kInfinite) b = std::min(b, d + rest);
        }
        best[owed * width + c] = b;
      }
    return best[(states - 1) * width + np];
  }

  Cost solve_transport(std::size_t r, const std::vector<int>& n) const {
    struct Arc {
      int to;
      int cap;
      Cost cost;
    };
    std::vector<Arc> arcs;
    std::vector<std::vector<int>> out;
    auto node = [&] {
      out.emplace_back();
      return static_cast<int>(out.size()) - 1;
    };
    auto arc = [&](int a, int b, int cap, Cost cost) {
      out[static_cast<std::size_t>(a)].push_back(static_cast<int>(arcs.size()));
      arcs.push_back({b, cap, cost});
      out[static_cast<std::size_t>(b)].push_back(static_cast<int>(arcs.size()));
      arcs.push_back({a, 0, -cost});
    };
    const int source = node(), sink = node(), end = node();
    arc(end, sink, 1, 0);
    std::vector<int> dep(nl_, -1), arr(nl_, -1);
    int units = 0;
    for (std::size_t l = 0; l < nl_; ++l) {
      const int supply = n[l] + (l == r ? 1 : 0);
      if (supply > 0) {
        dep[l] = node();
        arc(source, dep[l], supply, 0);
        arc(dep[l], end, 1, 0);
        units += supply;
      }
      if (n[l] > 0) {
        arr[l] = node();
        arc(arr[l], sink, n[l], 0);
      }
    }
    const int big = units;
    for (std::size_t a = 0; a < nl_; ++a) {
      if (dep[a] < 0) continue;
      for (std::size_t b = 0; b < nl_; ++b)
        if (arr[b] >= 0 && dist_[a * nl_ + b] < kInfinite) arc(dep[a], arr[b], big, dist_[a * nl_ + b]);
    }
    Cost total = 0;
    int flow = 0;
    const std::size_t nn = out.size();
    std::vector<Cost> best(nn);
    std::vector<int> via(nn);
    std::vector<char> queued(nn);
    std::deque<int> q;
    while (flow < units) {
      std::fill(best.begin(), best.end(), kInfinite);
      std::fill(via.begin(), via.end(), -1);
      best[static_cast<std::size_t>(source)] = 0;
      q.assign(1, source);
      std::fill(queued.begin(), queued.end(), 0);
      queued[static_cast<std::size_t>(source)] = 1;
      while (!q.empty()) {
        const int u = q.front();
        q.pop_front();
        queued[static_cast<std::size_t>(u)] = 0;
        for (int i : out[static_cast<std::size_t>(u)]) {
          const Arc& a = arcs[static_cast<std::size_t>(i)];
          if (a.cap <= 0) continue;
          const Cost c = best[static_cast<std::size_t>(u)] + a.cost;
          if (c < best[static_cast<std::size_t>(a.to)]) {
            best[static_cast<std::size_t>(a.to)] = c;
            via[static_cast<std::size_t>(a.to)] = i;
            if (!queued[static_cast<std::size_t>(a.to)]) {
              queued[static_cast<std::size_t>(a.to)] = 1;
              q.push_back(a.to);
            }
          }
        }
      }
      if (best[static_cast<std::size_t>(sink)] >= kInfinite) return kInfinite;  // an arrival no move reaches
      int push = units - flow;
      for (int v = sink; v != source;) {
        const Arc& a = arcs[static_cast<std::size_t>(via[static_cast<std::size_t>(v)])];
        push = std::min(push, a.cap);
        v = arcs[static_cast<std::size_t>(via[static_cast<std::size_t>(v)] ^ 1)].to;
      }
      for (int v = sink; v != source;) {
        const int i = via[static_cast<std::size_t>(v)];
        arcs[static_cast<std::size_t>(i)].cap -= push;
        arcs[static_cast<std::size_t>(i ^ 1)].cap += push;
        v = arcs[static_cast<std::size_t>(i ^ 1)].to;
      }
      flow += push;
      total += static_cast<Cost>(push) * best[static_cast<std::size_t>(sink)];
    }
    return total;
  }

  // before(o) of every grounding (see heuristic), and from it the possible ones.
  std::vector<char> possible_ops() const {
    const std::size_t no = t_.ops.size(), nb = t_.bag.size();
    const std::size_t w = (nb + 63) / 64;
    std::vector<char> possible(no, 1), initially(nf_, 0);
    for (int f : t_.initial) initially[static_cast<std::size_t>(f)] = 1;
    std::vector<std::vector<std::uint64_t>> before(no, std::vector<std::uint64_t>(w, 0));
    std::vector<std::uint64_t> acc(w), meet(w);
    for (bool pruned = true; pruned;) {
      std::vector<std::vector<int>> adders(nf_);
      for (std::size_t o = 0; o < no; ++o)
        if (possible[o])
          for (int f : t_.ops[o].add) adders[static_cast<std::size_t>(f)].push_back(static_cast<int>(o));
      for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t o = 0; o < no; ++o) {
          if (!possible[o]) continue;
          std::fill(acc.begin(), acc.end(), 0);
          for (int f : t_.ops[o].pre) {
            if (initially[static_cast<std::size_t>(f)]) continue;
            std::fill(meet.begin(), meet.end(), ~std::uint64_t{0});
            for (int a : adders[static_cast<std::size_t>(f)]) {
              const auto& b = before[static_cast<std::size_t>(a)];
              const auto ea = static_cast<std::size_t>(t_.ops[static_cast<std::size_t>(a)].entry);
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
      for (std::size_t o = 0; o < no; ++o) {
        if (!possible[o]) continue;
        const GroundOp& op = t_.ops[o];
        const auto e = static_cast<std::size_t>(op.entry);
        bool dead = !t_.bag[e].schema->repeatable && ((before[o][e / 64] >> (e % 64)) & 1U);
        for (int f : op.pre)
          dead = dead || (!initially[static_cast<std::size_t>(f)] && adders[static_cast<std::size_t>(f)].empty());
        if (dead) {
          possible[o] = 0;
          pruned = true;
        }
      }
    }
    return possible;
  }

  void precompute_heuristic() {
    const std::size_t nl = t_.locations.size();
    const std::size_t nb = t_.bag.size();
    nl_ = nl;
    const std::vector<char> possible = possible_ops();
    auto risk_of = [&](const GroundOp& op) { return t_.risk * -std::log(std::max(op.success, 1e-12)); };
    fixed_.assign(nb, kInfinite);
    required_.assign(nb, -1);
    min_in_.assign(nl, kInfinite);
    for (std::size_t e = 0; e < nb; ++e) {
      int req = -2;
      for (int o : t_.ops_of_entry[e]) {
        const GroundOp& op = t_.ops[static_cast<std::size_t>(o)];
        if (!possible[static_cast<std::size_t>(o)]) continue;
        const Cost c = to_units(op.time + risk_of(op));
        fixed_[e] = std::min(fixed_[e], c);
        req = (req == -2 || req == op.at) ? op.at : -1;
        if (op.move_to >= 0) {
          double best_travel = std::numeric_limits<double>::infinity();
          for (std::size_t from = 0; from < nl; ++from)
            best_travel = std::min(best_travel, t_.travel[from][static_cast<std::size_t>(op.move_to)]);
          const Cost in = to_units(op.time + best_travel * t_.tpd + risk_of(op));
          auto& m = min_in_[static_cast<std::size_t>(op.move_to)];
          m = std::min(m, in);
        }
      }
      required_[e] = req < 0 ? -1 : req;
    }
    // after_[e]: the one non-repeatable entry every possible grounding of e must come right after.
    after_.assign(nb, -1);
    for (std::size_t e = 0; e < nb; ++e) {
      int common = -2;
      for (int o : t_.ops_of_entry[e]) {
        if (!possible[static_cast<std::size_t>(o)]) continue;
        const int a = t_.ops[static_cast<std::size_t>(o)].after;
        common = (common == -2 || common == a) ? a : -1;
      }
      if (common >= 0 && !t_.bag[static_cast<std::size_t>(common)].schema->repeatable) after_[e] = common;
    }
    // loc_[e]: where e can only be done: its own place, or that of the entry it comes right after.
    loc_ = required_;
    for (std::size_t e = 0; e < nb; ++e)
      if (loc_[e] < 0 && after_[e] >= 0) loc_[e] = required_[static_cast<std::size_t>(after_[e])];

    // d: the cheapest base cost of going from a to b by the bag's moves (Floyd-Warshall; the
    // diagonal is the cheapest round trip). carry_time_: carry x the shortest move time.
    dist_.assign(nl * nl, kInfinite);
    carry_time_.assign(nl * nl, kInfinite);
    for (const GroundOp& op : t_.ops) {
      if (op.move_to < 0) continue;
      const auto b = static_cast<std::size_t>(op.move_to);
      for (std::size_t a = 0; a < nl; ++a) {
        if (a == b) continue;
        const double time = op.time + t_.travel[a][b] * t_.tpd;
        dist_[a * nl + b] = std::min(dist_[a * nl + b], to_units(time + risk_of(op)));
        carry_time_[a * nl + b] = std::min(carry_time_[a * nl + b], units_down(std::max(t_.carry, 0.0) * time));
      }
    }
    for (std::size_t a = 0; a < nl; ++a) carry_time_[a * nl + a] = 0;
    for (std::size_t m = 0; m < nl; ++m)
      for (std::size_t a = 0; a < nl; ++a)
        for (std::size_t b = 0; b < nl; ++b) {
          if (dist_[a * nl + m] < kInfinite && dist_[m * nl + b] < kInfinite)
            dist_[a * nl + b] = std::min(dist_[a * nl + b], dist_[a * nl + m] + dist_[m * nl + b]);
          if (carry_time_[a * nl + m] < kInfinite && carry_time_[m * nl + b] < kInfinite)
            carry_time_[a * nl + b] = std::min(carry_time_[a * nl + b], carry_time_[a * nl + m] + carry_time_[m * nl + b]);
        }

    // Arms: pickups and what each entry frees.
    std::vector<char> resource(nf_, 0);
    for (int f : t_.resources) resource[static_cast<std::size_t>(f)] = 1;
    pickup_.assign(nb, 0);
    frees_.assign(nb, 0);
    trips_ = !t_.resources.empty();
    for (std::size_t e = 0; e < nb; ++e) {
      bool all_pickups = false;
      bool first = true;
      for (int o : t_.ops_of_entry[e]) {
        if (!possible[static_cast<std::size_t>(o)]) continue;
        const GroundOp& op = t_.ops[static_cast<std::size_t>(o)];
        int adds = 0;
        for (int f : op.add) adds += resource[static_cast<std::size_t>(f)];
        bool consumes = false;
        for (int f : op.pre)
          if (resource[static_cast<std::size_t>(f)] && std::find(op.del.begin(), op.del.end(), f) != op.del.end())
            consumes = true;
        frees_[e] = std::max(frees_[e], adds);
        all_pickups = (first || all_pickups) && consumes && adds == 0;
        first = false;
      }
      pickup_[e] = !t_.bag[e].schema->repeatable && all_pickups;
      if (t_.bag[e].schema->repeatable && frees_[e] > 0) trips_ = false;
    }

    // Drop-offs: (3) of the heuristic.
    dropoffs_.clear();
    std::vector<int> owner(nf_, -1);  // carried fact -> drop-off candidate, -2 when shared
    std::vector<Dropoff> candidates;
    for (std::size_t e = 0; e < nb && t_.carry > 0.0; ++e) {
      if (t_.bag[e].schema->repeatable || loc_[e] < 0) continue;
      Dropoff d;
      d.entry = static_cast<int>(e);
      d.at = loc_[e];
      d.own = kInfinite;
      bool every = true, any = false;
      for (int o : t_.ops_of_entry[e]) {
        if (!possible[static_cast<std::size_t>(o)]) continue;
        const GroundOp& op = t_.ops[static_cast<std::size_t>(o)];
        any = true;
        bool carries = false;
        for (int f : op.pre)
          if (t_.carried[static_cast<std::size_t>(f)]) {
            carries = true;
            if (std::find(d.carried.begin(), d.carried.end(), f) == d.carried.end()) d.carried.push_back(f);
          }
        every = every && carries;
        d.own = std::min(d.own, units_down(t_.carry * op.time));
      }
      if (!any || !every) continue;
      const int id = static_cast<int>(candidates.size());
      for (int f : d.carried) {
        auto& ow = owner[static_cast<std::size_t>(f)];
        ow = ow == -1 ? id : -2;
      }
      candidates.push_back(std::move(d));
    }
    for (auto& d : candidates) {
      bool own_facts = true;
      for (int f : d.carried) own_facts = own_facts && owner[static_cast<std::size_t>(f)] >= 0;
      // Only the drop-off deletes its facts.
      for (std::size_t o = 0; o < t_.ops.size() && own_facts; ++o) {
        if (!possible[o] || t_.ops[o].entry == d.entry) continue;
        for (int f : t_.ops[o].del)
          if (std::find(d.carried.begin(), d.carried.end(), f) != d.carried.end()) own_facts = false;
      }
      if (!own_facts) continue;
      // The pickup: every possible grounding adding a fact of C, at its entry's place.
      Cost from = kInfinite;
      int pickup_at = -1;  // its one place, -1 when unknown or several
      bool first_pickup = true;
      for (std::size_t o = 0; o < t_.ops.size(); ++o) {
        if (!possible[o]) continue;
        const GroundOp& op = t_.ops[o];
        const bool adds = std::any_of(op.add.begin(), op.add.end(), [&](int f) {
          return std::find(d.carried.begin(), d.carried.end(), f) != d.carried.end();
        });
        if (!adds) continue;
        const int p = loc_[static_cast<std::size_t>(op.entry)];
        pickup_at = first_pickup || pickup_at == p ? p : -1;
        first_pickup = false;
        from = std::min(from, p < 0 ? Cost{0} : carry_time_[static_cast<std::size_t>(p) * nl + static_cast<std::size_t>(d.at)]);
      }
      d.from_pickup = from >= kInfinite ? 0 : from;  // no pickup left: only the held case counts
      d.pickup_at = pickup_at;
      dropoffs_.push_back(std::move(d));
    }
    // (2c): one depot, and the capacity M.
    depot_ = dropoffs_.empty() ? -1 : dropoffs_.front().pickup_at;
    for (const Dropoff& d : dropoffs_)
      if (d.pickup_at != depot_) depot_ = -1;
    if (depot_ >= 0) {
      std::vector<char> counted(nf_, 0);
      for (int f : t_.resources) counted[static_cast<std::size_t>(f)] = 1;
      for (std::size_t f = 0; f < nf_; ++f)
        if (t_.carried[f]) counted[f] = 1;
      for (std::size_t o = 0; o < t_.ops.size() && depot_ >= 0; ++o) {
        if (!possible[o]) continue;
        const GroundOp& op = t_.ops[o];
        int added = 0, removed = 0;
        for (int f : op.add) added += counted[static_cast<std::size_t>(f)];
        for (int f : op.del)
          if (counted[static_cast<std::size_t>(f)] && std::find(op.pre.begin(), op.pre.end(), f) != op.pre.end()) ++removed;
        if (added > removed) depot_ = -1;
      }
      capacity_ = 0;
      for (int f : t_.initial) capacity_ += counted[static_cast<std::size_t>(f)];
      marker_.assign(nl, 0);
      stride_.assign(nl, 0);
      double states = 1.0;
      std::uint64_t stride = 1;
      for (std::size_t l = 0; l < nl; ++l) {
        int owed = 0;
        for (const Dropoff& d : dropoffs_) owed += d.at == static_cast<int>(l) ? 1 : 0;
        marker_[l] = owed + 1;
        stride_[l] = stride;
        stride *= static_cast<std::uint64_t>(owed + 2);
        states *= owed + 2;
      }
      // The program's states bound its work (the first call may visit most of them: about 50 ms
      // for 8e6, 16 items on 8 shelves); beyond 1e7 the walk or the flow of (2b) stands alone.
      if (capacity_ <= 0 || states * static_cast<double>(nl) * (capacity_ + 1) > 1e7) depot_ = -1;
    }
    digits_.assign(nl, 0);
    // stay_: a move to where the robot already is (no travel). walk_: the most arrivals any
    // state can owe (1 per place, or the trips its pickups force) are few enough for the walk.
    stay_.assign(nl, kInfinite);
    for (const GroundOp& op : t_.ops)
      if (op.move_to >= 0) {
        auto& st = stay_[static_cast<std::size_t>(op.move_to)];
        st = std::min(st, to_units(op.time + risk_of(op)));
      }
    std::vector<int> pickups_at(nl, 0);
    for (std::size_t e = 0; e < nb; ++e)
      if (pickup_[e] && loc_[e] >= 0) ++pickups_at[static_cast<std::size_t>(loc_[e])];
    double product = 1.0;
    const int cap = std::max<int>(1, static_cast<int>(t_.resources.size()));
    for (std::size_t l = 0; l < nl; ++l)
      product *= 1.0 + std::max(1, trips_ ? (pickups_at[l] + cap - 1) / cap : 0);
    walk_ = product <= 8192.0;
    strong_ = t_.carry >= 0.0 && t_.tpd >= 0.0;
    visits_.assign(nl, 0);
    pickups_.assign(nl, 0);
    frees_at_.assign(nl, 0);
  }

  static bool test(const State& s, std::size_t i) { return (s.bits[i / 64] >> (i % 64)) & 1U; }
  static void set(State& s, std::size_t i) { s.bits[i / 64] |= std::uint64_t{1} << (i % 64); }
  static void clear(State& s, std::size_t i) { s.bits[i / 64] &= ~(std::uint64_t{1} << (i % 64)); }

  const Task& t_;
  std::size_t nf_;
  std::size_t words_ = 0;
  std::size_t nl_ = 0;
  std::vector<Cost> fixed_;
  std::vector<int> required_;
  std::vector<Cost> min_in_;
  std::vector<int> after_;            // see heuristic: the dead-end test
  std::vector<int> loc_;              // where an entry can only be done, or -1
  std::vector<Cost> dist_;            // [a * places + b]: d(a, b), (2b)
  std::vector<Cost> carry_time_;      // [a * places + b]: carry x shortest move time, (3)
  std::vector<char> pickup_;          // entries that take an arm
  std::vector<int> frees_;            // arms an entry can free
  std::vector<Dropoff> dropoffs_;
  bool trips_ = false;                // T(L) applies
  bool walk_ = false;                 // (2b) by the walk rather than the flow
  std::vector<Cost> stay_;            // a move to where the robot is, per place
  int depot_ = -1;                    // (2c): the one pickup place, or -1
  int capacity_ = 0;                  // (2c): M
  std::vector<int> marker_;           // (2c): per place, the digit meaning "an arrival only"
  std::vector<std::uint64_t> stride_; // (2c): mixed radix of the owed digits
  mutable std::vector<int> digits_;
  mutable std::unordered_map<std::uint64_t, Cost> tour_memo_;
  bool strong_ = false;               // (2b) and (3) apply
  std::vector<std::size_t> carried_;  // facts that count as carried
  std::vector<char> blocked_;         // [entry * bag + previous entry]: not_after forbids it
  mutable std::vector<char> need_;    // heuristic scratch
  mutable std::vector<int> visits_, pickups_, frees_at_;
  mutable std::string key_;
  mutable std::vector<Cost> walk_scratch_;
  mutable std::unordered_map<std::string, Cost> transport_cache_;
};

// ---- the search driver -----------------------------------------------------------------

struct SearchNode {
  std::int32_t parent = -1;
  std::int32_t op = -1;
  Cost g = 0;
  Cost h = 0;
  double probability = 1.0, time = 0.0, reward = 0.0;
  State state;
  std::size_t hash = 0;  // of state, kept for the closed table
};

// The closed table holds node ids and reads the states from the nodes: no second copy of
// each state (that copy and its allocation were a fifth of the planner's time).
struct ClosedHash {
  const std::vector<SearchNode>* nodes;
  std::size_t operator()(std::int32_t id) const noexcept { return (*nodes)[static_cast<std::size_t>(id)].hash; }
};
struct ClosedEqual {
  const std::vector<SearchNode>* nodes;
  bool operator()(std::int32_t a, std::int32_t b) const {
    return (*nodes)[static_cast<std::size_t>(a)].state == (*nodes)[static_cast<std::size_t>(b)].state;
  }
};

// An open list decides the order of expansion; the driver is the same for all.
class OpenList {
 public:
  virtual ~OpenList() = default;
  virtual void push(std::int32_t node, Cost f) = 0;
  virtual std::int32_t pop() = 0;  // precondition: !empty()
  virtual bool empty() const = 0;
  virtual std::size_t size() const = 0;
  virtual void for_each(const std::function<void(std::int32_t)>& f) const = 0;  // any order
};

class FifoOpenList final : public OpenList {
 public:
  void push(std::int32_t n, Cost) override { q_.push_back(n); }
  std::int32_t pop() override {
    const auto n = q_.front();
    q_.pop_front();
    return n;
  }
  bool empty() const override { return q_.empty(); }
  std::size_t size() const override { return q_.size(); }
  void for_each(const std::function<void(std::int32_t)>& f) const override {
    for (auto n : q_) f(n);
  }

 private:
  std::deque<std::int32_t> q_;
};

class LifoOpenList final : public OpenList {
 public:
  void push(std::int32_t n, Cost) override { pending_.push_back(n); }
  // Children are pushed in bag order; pop the first-pushed of the newest batch first so that
  // depth-first search visits them in bag order.
  std::int32_t pop() override {
    flush();
    const auto n = s_.back();
    s_.pop_back();
    return n;
  }
  bool empty() const override { return s_.empty() && pending_.empty(); }
  std::size_t size() const override { return s_.size() + pending_.size(); }
  void for_each(const std::function<void(std::int32_t)>& f) const override {
    for (auto n : s_) f(n);
    for (auto n : pending_) f(n);
  }

 private:
  void flush() {
    s_.insert(s_.end(), pending_.rbegin(), pending_.rend());
    pending_.clear();
  }
  std::vector<std::int32_t> s_, pending_;
};

// A binary heap in a vector (std::push_heap), so that its entries can be read for a bound.
class BestFirstOpenList final : public OpenList {
 public:
  void push(std::int32_t n, Cost f) override {
    q_.push_back(Entry{f, seq_++, n});
    std::push_heap(q_.begin(), q_.end());
  }
  std::int32_t pop() override {
    std::pop_heap(q_.begin(), q_.end());
    const auto n = q_.back().node;
    q_.pop_back();
    return n;
  }
  bool empty() const override { return q_.empty(); }
  std::size_t size() const override { return q_.size(); }
  void for_each(const std::function<void(std::int32_t)>& f) const override {
    for (const auto& e : q_) f(e.node);
  }

 private:
  struct Entry {
    Cost f;
    std::uint64_t seq;  // ties: first pushed first
    std::int32_t node;
    bool operator<(const Entry& o) const { return f != o.f ? f > o.f : seq > o.seq; }
  };
  std::vector<Entry> q_;
  std::uint64_t seq_ = 0;
};

// One search. kAstar orders by g + w h (w = 1 unless weighted, for anytime) and keeps, per
// state, the cheapest node reached: a state reached more cheaply is opened again, which weighted
// A*'s bound needs. `bound` (an incumbent's cost) prunes every node whose g + h reaches it.
class Search {
 public:
  Search(const Task& t, const Space& sp, SearchAlgorithm a, std::size_t max_nodes, StopCheck& stop,
         double weight = 1.0, Cost bound = kInfinite)
      : t_(t), sp_(sp), alg_(a), max_nodes_(max_nodes), stop_(stop), weight_(weight), bound_(bound) {
    if (a == SearchAlgorithm::kAstar)
      open_ = std::make_unique<BestFirstOpenList>();
    else if (a == SearchAlgorithm::kBfs)
      open_ = std::make_unique<FifoOpenList>();
    else
      open_ = std::make_unique<LifoOpenList>();
  }

  // Runs to completion or to the node budget. Returns the goal node, or -1.
  std::int32_t search(StageStats& stats) {
    SearchNode root;
    root.state = sp_.initial();
    root.h = use_h() ? sp_.heuristic(root.state) : 0;
    if (root.h >= kInfinite || root.h >= bound_) return -1;
    nodes_.push_back(std::move(root));
    open_->push(0, f_of(nodes_[0]));
    nodes_[0].hash = StateHash{}(nodes_[0].state);
    if (alg_ == SearchAlgorithm::kAstar) closed_.insert(0);
    while (!open_->empty()) {
      if (stop_.stopped()) {
        stats.exhausted = false;
        break;
      }
      peak_open_ = std::max(peak_open_, open_->size());
      const std::int32_t id = open_->pop();
      const SearchNode& n = nodes_[static_cast<std::size_t>(id)];
      if (alg_ == SearchAlgorithm::kAstar) {
        auto it = closed_.find(id);
        if (it != closed_.end() && *it != id) continue;  // reached more cheaply since
      }
      if (prune() && best_ >= 0 && n.g + n.h >= nodes_[static_cast<std::size_t>(best_)].g) continue;
      if (n.g + n.h >= bound_) continue;
      if (sp_.goal(n.state)) {
        if (best_ < 0 || n.g < nodes_[static_cast<std::size_t>(best_)].g) best_ = id;
        if (alg_ == SearchAlgorithm::kAstar) break;  // the first goal popped is optimal
        continue;
      }
      ++stats.expanded;
      if (!expand(id, stats)) {
        stats.exhausted = false;
        cut_ = id;  // its children are only partly generated: it stays in the lower bound
        break;
      }
    }
    // Nodes are never freed during a search, so the stored nodes at the end are the peak.
    stats.peak_nodes = std::max(stats.peak_nodes, nodes_.size());
    stats.memory_bytes = std::max(stats.memory_bytes, memory_bytes());
    return best_;
  }

  const std::vector<SearchNode>& nodes() const { return nodes_; }

  // A lower bound on the optimal cost, valid whenever the search stops (finished or not) for
  // A* at any weight: states reached more cheaply are opened again, so some node of an optimal
  // plan is in the open list with its optimal g, and g + h <= C* for it; or it was pruned at
  // the bound U (g + h >= U), and then C* >= U; or it is the goal just popped. So
  // C* >= min(U, g(goal found), min over open of g + h); a stale open entry only lowers it.
  Cost lower_bound() const {
    Cost lb = bound_;
    if (best_ >= 0) lb = std::min(lb, nodes_[static_cast<std::size_t>(best_)].g);
    if (cut_ >= 0) lb = std::min(lb, nodes_[static_cast<std::size_t>(cut_)].g + nodes_[static_cast<std::size_t>(cut_)].h);
    open_->for_each([&](std::int32_t id) {
      const SearchNode& n = nodes_[static_cast<std::size_t>(id)];
      lb = std::min(lb, n.g + n.h);
    });
    return lb;
  }

  // The search's own structures: nodes with their states, the open list, the closed table,
  // and the heuristic's caches.
  std::size_t memory_bytes() const {
    return nodes_.capacity() * sizeof(SearchNode) + nodes_.size() * sp_.state_bytes() +
           peak_open_ * 2 * sizeof(std::int64_t) + closed_.size() * (sizeof(std::int32_t) + 2 * sizeof(void*)) +
           sp_.heuristic_bytes();
  }

 private:
  Cost f_of(const SearchNode& n) const {
    if (weight_ == 1.0) return n.g + n.h;
    return n.g + static_cast<Cost>(std::llround(weight_ * static_cast<double>(n.h)));
  }

  bool use_h() const { return alg_ == SearchAlgorithm::kAstar; }
  bool prune() const { return alg_ == SearchAlgorithm::kBfs || alg_ == SearchAlgorithm::kDfs; }

  bool expand(std::int32_t id, StageStats& stats) {
    for (std::size_t e = 0; e < t_.bag.size(); ++e) {
      for (int o : t_.ops_of_entry[e]) {
        const GroundOp& op = t_.ops[static_cast<std::size_t>(o)];
        const SearchNode& parent = nodes_[static_cast<std::size_t>(id)];
        if (!sp_.applicable(parent.state, op)) continue;
        // A move back to where the robot is helps only when that move is still owed.
        if (op.move_to >= 0 && op.move_to == parent.state.robot && sp_.used(parent.state, op.entry)) continue;
        if (nodes_.size() >= max_nodes_) return false;
        SearchNode child;
        child.parent = id;
        child.op = o;
        const auto [c, time] = sp_.cost(parent.state, op);
        child.g = parent.g + c;
        child.probability = parent.probability * op.success;
        child.time = parent.time + time;
        child.reward = parent.reward + op.reward;
        child.state = sp_.apply(parent.state, op);
        if (use_h()) {
          child.h = sp_.heuristic(child.state);
          if (child.h >= kInfinite) continue;
        }
        if (prune() && best_ >= 0 && child.g >= nodes_[static_cast<std::size_t>(best_)].g) continue;
        if (child.g + child.h >= bound_) continue;
        const auto cid = static_cast<std::int32_t>(nodes_.size());
        const Cost f = f_of(child);
        const Cost g = child.g;
        if (use_h()) child.hash = StateHash{}(child.state);
        nodes_.push_back(std::move(child));  // `parent` is not used after this
        if (use_h()) {
          // Duplicate detection: keep a state's cheapest node; a cheaper one replaces it.
          auto it = closed_.find(cid);
          if (it != closed_.end()) {
            if (nodes_[static_cast<std::size_t>(*it)].g <= g) {
              nodes_.pop_back();
              continue;
            }
            closed_.erase(it);
          }
          closed_.insert(cid);
        }
        ++stats.generated;
        open_->push(cid, f);
      }
    }
    return true;
  }

  const Task& t_;
  const Space& sp_;
  SearchAlgorithm alg_;
  std::size_t max_nodes_;
  StopCheck& stop_;
  double weight_;
  Cost bound_;
  std::unique_ptr<OpenList> open_;
  std::vector<SearchNode> nodes_;
  std::unordered_set<std::int32_t, ClosedHash, ClosedEqual> closed_{64, ClosedHash{&nodes_}, ClosedEqual{&nodes_}};
  std::int32_t best_ = -1;
  std::int32_t cut_ = -1;
  std::size_t peak_open_ = 0;
};

// The original's baseline: every permutation of the bag, each entry exactly once.
std::vector<int> permutations_baseline(const Task& t, const Space& sp, StageStats& stats, Cost& best_cost,
                                       StopCheck& stop) {
  std::vector<int> order(t.bag.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::vector<int> best_ops;
  best_cost = kInfinite;
  std::vector<int> ops;
  do {
    if (stop.stopped()) {
      stats.exhausted = false;
      break;
    }
    ++stats.expanded;
    State s = sp.initial();
    Cost g = 0;
    ops.clear();
    bool ok = true;
    for (int e : order) {
      int chosen = -1;
      for (int o : t.ops_of_entry[static_cast<std::size_t>(e)])
        if (sp.applicable(s, t.ops[static_cast<std::size_t>(o)])) {
          chosen = o;
          break;
        }
      if (chosen < 0) {
        ok = false;
        break;
      }
      g += sp.cost(s, t.ops[static_cast<std::size_t>(chosen)]).first;
      s = sp.apply(s, t.ops[static_cast<std::size_t>(chosen)]);
      ops.push_back(chosen);
    }
    if (ok && g < best_cost) {
      best_cost = g;
      best_ops = ops;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return best_ops;
}

}  // namespace

PlanningResult plan(const Domain& domain, const FactBase& facts, const std::string& robot_at,
                    const std::vector<GoalAction>& goals, const PlanningOptions& options) {
  const auto t0 = Clock::now();
  PlanningResult out;
  out.algorithm = options.algorithm;
  auto stamp = [&] { out.stats.microseconds = std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); };

  Task task;
  task.risk = domain.planning.risk_weight;
  task.tpd = domain.planning.time_per_distance;
  task.carry = domain.planning.carry_weight;
  FactBase initial = facts;
  for (const auto& arm : domain.robot.arms) {
    bool busy = false;
    for (const auto& f : facts.facts())
      if (f.functor == "holding" && !f.args.empty() && f.args.front().str() == arm) busy = true;
    if (!busy) initial.add(Term("free", {Term(arm)}));
  }

  // The bag B: every goal action decomposed, identical primitives once, in decision order.
  for (const auto& g : goals) {
    const GoalActionSchema* gs = domain.goal_action(g.action.functor);
    if (!gs) {
      out.problem = "no decomposition for goal action " + g.action.str();
      stamp();
      return out;
    }
    Bindings b = bind_params(gs->params, g.action);
    if (!gs->where.empty()) {
      auto sols = initial.all_solutions(gs->where, {}, b);
      if (sols.empty()) {
        out.problem = "cannot decompose " + g.action.str() + ": nothing known satisfies its 'where'";
        stamp();
        return out;
      }
      b = sols.front();
    }
    for (const auto& step : gs->steps) {
      Term t = substitute(step, b);
      const PrimitiveSchema* ps = domain.primitive(t.functor);
      if (!ps || !t.is_ground()) {
        out.problem = "goal action " + g.action.str() + " has an unknown or unbound step " + t.str();
        stamp();
        return out;
      }
      const bool dup = std::any_of(task.bag.begin(), task.bag.end(), [&](const BagEntry& e) { return e.term == t; });
      if (dup) continue;
      out.bag.push_back(t.str());
      task.bag.push_back(BagEntry{t, label_of(*ps, t), ps, ps->moves_robot_to.has_value()});
    }
  }

  Grounder grounder(domain, task);
  if (std::string err = grounder.ground(initial); !err.empty()) {
    out.problem = err;
    stamp();
    return out;
  }
  task.robot = grounder.location_id(robot_at);
  for (const auto& arm : domain.robot.arms)
    if (const int f = grounder.find_fact(Term("free", {Term(arm)})); f >= 0) task.resources.push_back(f);
  Space space(task);
  Cost h0 = 0;  // h at the start: a proven lower bound on the optimal cost
  if (options.algorithm == SearchAlgorithm::kAstar || options.algorithm == SearchAlgorithm::kAnytime) {
    h0 = space.heuristic(space.initial());
    out.start_heuristic = h0 >= kInfinite ? std::numeric_limits<double>::infinity() : static_cast<double>(h0) / kUnits;
  }

  StopCheck stop(options.stop);
  const std::size_t max_nodes = options.max_nodes ? options.max_nodes : domain.planning.max_nodes;
  std::vector<int> ops;
  // The explored tree of `search`, bounded, with the path to `goal` always kept; its ops.
  auto take_result = [&](const Search& search, std::int32_t goal) {
    const auto& nodes = search.nodes();
    out.tree = InferenceTree{};
    ops.clear();
    std::vector<std::int32_t> path;
    for (std::int32_t id = goal; id > 0; id = nodes[static_cast<std::size_t>(id)].parent) path.push_back(id);
    std::reverse(path.begin(), path.end());
    std::vector<std::int32_t> remap(nodes.size(), -1);
    out.tree.nodes.reserve(std::min(nodes.size(), options.tree_nodes) + path.size());
    auto keep_node = [&](std::int32_t id) {
      if (id <= 0 || remap[static_cast<std::size_t>(id)] >= 0) return;
      const SearchNode& n = nodes[static_cast<std::size_t>(id)];
      TreeNode tn;
      tn.parent = n.parent > 0 ? remap[static_cast<std::size_t>(n.parent)] : -1;
      const GroundOp& op = task.ops[static_cast<std::size_t>(n.op)];
      tn.label = task.bag[static_cast<std::size_t>(op.entry)].label;
      tn.score = static_cast<double>(n.g) / kUnits;
      tn.complete = space.goal(n.state);
      tn.values["probability"] = n.probability;
      tn.values["time"] = n.time;
      tn.values["reward"] = n.reward;
      if (n.h) tn.values["h"] = static_cast<double>(n.h) / kUnits;
      remap[static_cast<std::size_t>(id)] = out.tree.add(std::move(tn));
    };
    for (std::size_t id = 1; id < nodes.size() && out.tree.nodes.size() < options.tree_nodes; ++id) {
      const auto p = nodes[id].parent;
      if (p <= 0 || remap[static_cast<std::size_t>(p)] >= 0) keep_node(static_cast<std::int32_t>(id));
    }
    for (auto id : path) keep_node(id);
    for (auto id : path) out.tree.chosen.push_back(remap[static_cast<std::size_t>(id)]);
    out.tree.truncated = out.tree.nodes.size() < nodes.size() - 1;
    for (auto id : path) ops.push_back(nodes[static_cast<std::size_t>(id)].op);
  };

  if (options.algorithm == SearchAlgorithm::kPermutations) {
    Cost c = 0;
    ops = permutations_baseline(task, space, out.stats, c, stop);
    out.found = c < kInfinite;
    out.bound = out.found && out.stats.exhausted ? 1.0 : std::numeric_limits<double>::infinity();
  } else if (options.algorithm == SearchAlgorithm::kAnytime) {
    // Weighted A* that tightens: each search reuses the grounded task, the heuristic's tables
    // and the incumbent's cost as a pruning bound; the incumbent is replaced only by cheaper.
    Cost incumbent = kInfinite;
    Cost lower = h0 >= kInfinite ? 0 : h0;  // the best proven lower bound on the optimal cost
    out.bound = std::numeric_limits<double>::infinity();
    bool done = false;
    for (std::size_t k = 0; k < options.anytime_weights.size() && !done; ++k) {
      const double w = std::max(1.0, options.anytime_weights[k]);
      StageStats st;
      Search search(task, space, SearchAlgorithm::kAstar, max_nodes, stop, w, incumbent);
      const std::int32_t goal = search.search(st);
      out.stats.expanded += st.expanded;
      out.stats.generated += st.generated;
      out.stats.peak_nodes = std::max(out.stats.peak_nodes, st.peak_nodes);
      out.stats.memory_bytes = std::max(out.stats.memory_bytes, st.memory_bytes);
      if (goal >= 0) {
        const Cost c = search.nodes()[static_cast<std::size_t>(goal)].g;
        if (c < incumbent) {
          incumbent = c;
          take_result(search, goal);
          out.found = true;
        }
      }
      lower = std::max(lower, std::min(search.lower_bound(), incumbent));
      if (out.found && lower > 0)
        out.bound = std::min(out.bound, static_cast<double>(incumbent) / static_cast<double>(lower));
      if (!st.exhausted) break;  // stopped or out of nodes: the bounds so far stand
      ++out.iterations;
      // Finished: a plan within w of optimal, or nothing below the incumbent (which is optimal).
      if (goal < 0 || w == 1.0 || lower >= incumbent) {
        if (out.found) out.bound = 1.0;
        done = true;
      } else {
        out.bound = std::min(out.bound, w);
      }
    }
    out.lower_bound = static_cast<double>(lower) / kUnits;
    // No plan exists only if a finished search found none with no incumbent to prune by.
    out.stats.exhausted = done;
  } else {
    Search search(task, space, options.algorithm, max_nodes, stop);
    const std::int32_t goal = search.search(out.stats);
    take_result(search, goal);
    out.found = goal >= 0;
    // A* stops at its first goal (optimal); the others are exact once they ran to the end.
    const bool exact = out.stats.exhausted || (options.algorithm == SearchAlgorithm::kAstar && out.found);
    out.bound = out.found && exact ? 1.0 : std::numeric_limits<double>::infinity();
  }

  out.stopped_by = stop.reason();
  if (!stop.reason().empty()) {
    // Stopped from outside. Only anytime's plan so far is an answer (with its bound); it says
    // why it may not be optimal.
    if (options.algorithm != SearchAlgorithm::kAnytime) out.found = false;
    if (!out.found || out.bound > 1.0) out.problem = stop.reason();
    if (!out.found) {
      out.bound = std::numeric_limits<double>::infinity();
      stamp();
      return out;
    }
  }
  if (!out.found) {
    out.problem = out.stats.exhausted ? "no valid ordering of the primitive actions reaches every goal"
                                      : "the planner stopped at its node budget without a plan";
    stamp();
    return out;
  }
  State s = space.initial();
  Cost total = 0;
  for (int o : ops) {
    const GroundOp& op = task.ops[static_cast<std::size_t>(o)];
    const auto [c, time] = space.cost(s, op);
    total += c;
    s = space.apply(s, op);
    const BagEntry& be = task.bag[static_cast<std::size_t>(op.entry)];
    out.plan.steps.push_back(PlanStep{be.term, be.label, op.success, time, op.reward});
    out.plan.probability *= op.success;
    out.plan.time += time;
    out.plan.reward += op.reward;
  }
  out.plan.cost = static_cast<double>(total) / kUnits;
  stamp();
  return out;
}

}  // namespace situate
