#include "inference/planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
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
  int robot = -1;
  double risk = 0.0, tpd = 1.0, carry = 0.0;
};

double eval_value(const Domain& d, const ValueSpec& v, const Bindings& b) {
  if (v.attribute.empty()) return v.constant;
  const Term* of = b.find(v.of);
  if (!of) return v.fallback;
  const Item* item = d.item(of->str());
  if (!item) return v.fallback;
  auto it = item->attributes.find(v.attribute);
  return it == item->attributes.end() ? v.fallback : it->second;
}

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
  //  (1) Every unused non-move entry must still be done once; each of its groundings costs
  //      at least `fixed_` (its time and risk; carrying only adds), and these steps are
  //      distinct from one another and from moves.
  //  (2) Every location L in R(s) must still be entered by a move: the unused moves' own
  //      destinations, and the places where an unused entry can only be done, other than
  //      where the robot is. A move enters one location, so distinct L need distinct moves,
  //      each costing at least min_in_(L) (the cheapest move into L from anywhere).
  // The sum of (1) and (2) never exceeds the true remaining cost: h is admissible. It is also
  // consistent: a non-move step lowers (1) by at most its own cost and cannot add to R(s)
  // (it happens where the robot is); a move into L lowers (2) by at most min_in_(L), which is
  // at most its cost. So A* with a closed list returns an optimal plan.
  //  (3) Dead ends get infinity: an unused entry that may only come right after a
  //      non-repeatable entry already done (and not done last) can never be done. This only
  //      removes states from which no plan exists, so (1)+(2) stay admissible and consistent
  //      on the others; it keeps weighted A* from diving into the subtree below a search
  //      whose grasp was skipped (restocking with both arms full).
  Cost heuristic(const State& s) const {
    Cost h = 0;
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
      h += fixed_[e];
      if (required_[e] >= 0 && required_[e] != s.robot) need[static_cast<std::size_t>(required_[e])] = 1;
    }
    for (std::size_t l = 0; l < need.size(); ++l) {
      if (!need[l]) continue;
      if (min_in_[l] >= kInfinite) return kInfinite;
      h += min_in_[l];
    }
    return h;
  }

  std::size_t state_bytes() const { return sizeof(State) + words_ * sizeof(std::uint64_t); }

 private:
  void precompute_heuristic() {
    const std::size_t nl = t_.locations.size();
    fixed_.assign(t_.bag.size(), kInfinite);
    required_.assign(t_.bag.size(), -1);
    min_in_.assign(nl, kInfinite);
    for (std::size_t e = 0; e < t_.bag.size(); ++e) {
      int req = -2;
      for (int o : t_.ops_of_entry[e]) {
        const GroundOp& op = t_.ops[static_cast<std::size_t>(o)];
        const Cost c = to_units(op.time + t_.risk * -std::log(std::max(op.success, 1e-12)));
        fixed_[e] = std::min(fixed_[e], c);
        req = (req == -2 || req == op.at) ? op.at : -1;
        if (op.move_to >= 0) {
          double best_travel = std::numeric_limits<double>::infinity();
          for (std::size_t from = 0; from < nl; ++from)
            best_travel = std::min(best_travel, t_.travel[from][static_cast<std::size_t>(op.move_to)]);
          const Cost in = to_units(op.time + best_travel * t_.tpd + t_.risk * -std::log(std::max(op.success, 1e-12)));
          auto& m = min_in_[static_cast<std::size_t>(op.move_to)];
          m = std::min(m, in);
        }
      }
      required_[e] = req < 0 ? -1 : req;
    }
    // after_[e]: the one non-repeatable entry every grounding of e must come right after.
    after_.assign(t_.bag.size(), -1);
    for (std::size_t e = 0; e < t_.bag.size(); ++e) {
      int common = -2;
      for (int o : t_.ops_of_entry[e]) {
        const int a = t_.ops[static_cast<std::size_t>(o)].after;
        common = (common == -2 || common == a) ? a : -1;
      }
      if (common >= 0 && !t_.bag[static_cast<std::size_t>(common)].schema->repeatable) after_[e] = common;
    }
  }

  static bool test(const State& s, std::size_t i) { return (s.bits[i / 64] >> (i % 64)) & 1U; }
  static void set(State& s, std::size_t i) { s.bits[i / 64] |= std::uint64_t{1} << (i % 64); }
  static void clear(State& s, std::size_t i) { s.bits[i / 64] &= ~(std::uint64_t{1} << (i % 64)); }

  const Task& t_;
  std::size_t nf_;
  std::size_t words_ = 0;
  std::vector<Cost> fixed_;
  std::vector<int> required_;
  std::vector<Cost> min_in_;
  std::vector<int> after_;            // see heuristic: the dead-end test
  std::vector<std::size_t> carried_;  // facts that count as carried
  std::vector<char> blocked_;         // [entry * bag + previous entry]: not_after forbids it
  mutable std::vector<char> need_;    // heuristic scratch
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

  // The search's own structures: nodes with their states, the open list, the closed table.
  std::size_t memory_bytes() const {
    return nodes_.capacity() * sizeof(SearchNode) + nodes_.size() * sp_.state_bytes() +
           peak_open_ * 2 * sizeof(std::int64_t) + closed_.size() * (sizeof(std::int32_t) + 2 * sizeof(void*));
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
  Space space(task);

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
    Cost lower = 0;  // the best proven lower bound on the optimal cost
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
