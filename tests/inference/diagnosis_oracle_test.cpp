// A slower, independent oracle for the exact diagnosis on 10-12-item stores, where the paper's
// full tree (every ordering) no longer finishes: every assignment of each fact seen to one of
// its explanations and of each unaccounted item to an unobserved shelf (with an explanation) or
// to none, scored by the domain's weighted features; on a tie, the agent's shortest route over
// the shelves it visits (every order tried), then the smallest sequence key over the orders of
// that route. Written from the domain and the state alone, apart from inference/diagnosis/ (no
// Problem, explanation, ranking, route or key code). The exact method's answer must be the
// oracle's: its score, features, route, placements and sequence key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "inference/diagnosis.hpp"
#include "inference/generator.hpp"
#include "tests/support/generated.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

constexpr double kEps = 1e-9;

struct Cause {
  Term action;
  std::vector<Term> produces;
  double prior = 0.0;
  int support = 0;
  // What it adds to each scoring feature (a count, its prior, its support; 0 for a
  // distribution), and the groups of each distribution feature its facts fall in.
  std::vector<double> adds;
  std::vector<std::vector<int>> groups;
};

// One thing to explain: a fact seen at an observed shelf (explained there), or an unaccounted
// item (placed at an unobserved shelf, or nowhere).
struct Thing {
  std::string item;
  int rank = 0;
  int seen_at = -1;                       // the observed shelf, or -1: unaccounted
  std::vector<std::vector<Cause>> cause;  // [shelf]: its explanations there
};

class Oracle {
 public:
  Oracle(const Domain& d, const WorldState& s) : d_(d), spec_(d.diagnosis) {
    kb_ = d.static_facts();
    for (const Term& f : s.facts) kb_.add(f);
    for (const std::string& v : variables_of(*spec_.visit)) {
      shelf_var_ = v;
      break;
    }
    for (const std::string& v : variables_of(*spec_.observes))
      if (v != shelf_var_) {
        item_var_ = v;
        break;
      }
    const std::size_t n = spec_.contexts.size();
    observed_.assign(n, 0);
    std::map<int, std::vector<std::string>> seen;  // the latest observation of each shelf
    for (const Observation& o : s.observations) {
      const int c = shelf(o.at.value_or(""));
      if (c < 0) continue;
      observed_[static_cast<std::size_t>(c)] = 1;
      auto& items = seen[c];
      items.clear();
      for (const Term& t : o.seen) items.push_back(t.str());
      current_ = c;
    }
    if (current_ >= 0 && seen[current_].empty()) current_ = -1;  // seen empty: never visited
    auto rank = [&](const std::string& item) {
      for (std::size_t i = 0; i < s.report.size(); ++i)
        if (s.report[i].item == item) return static_cast<int>(i);
      return static_cast<int>(s.report.size());
    };
    std::set<std::string> accounted;
    for (const auto& [c, items] : seen)
      for (const std::string& i : items) {
        accounted.insert(i);
        Thing t{i, rank(i), c, std::vector<std::vector<Cause>>(n)};
        t.cause[static_cast<std::size_t>(c)] = causes(i, c);
        things_.push_back(std::move(t));
        must_visit_ |= 1U << c;
      }
    std::vector<std::string> expected;
    for (const Placement& p : s.report) expected.push_back(p.item);
    for (const Placement& p : s.beliefs) expected.push_back(p.item);
    std::set<std::string> done;
    for (const std::string& i : expected) {
      if (accounted.count(i) || !done.insert(i).second) continue;
      Thing t{i, rank(i), -1, std::vector<std::vector<Cause>>(n)};
      for (std::size_t c = 0; c < n; ++c)
        if (!observed_[c]) t.cause[c] = causes(i, static_cast<int>(c));
      things_.push_back(std::move(t));
    }
    // The reported distribution of each distribution feature, by group, and every cause's
    // part of each feature.
    const std::size_t nh = spec_.scoring.size();
    group_index_.resize(nh);
    reported_.resize(nh);
    for (std::size_t h = 0; h < nh; ++h)
      if (spec_.scoring[h].kind == ScoringFeature::Kind::kDistribution)
        for (const Placement& p : s.report)
          if (const std::string g = group(h, seen_fact(p.item, p.location)); !g.empty()) {
            const auto id = static_cast<std::size_t>(group_id(h, g));
            reported_[h].resize(std::max(reported_[h].size(), id + 1), 0.0);
            reported_[h][id] += 1.0;
          }
    for (Thing& t : things_)
      for (auto& per_shelf : t.cause)
        for (Cause& c : per_shelf) annotate(c);
    for (std::size_t h = 0; h < nh; ++h) reported_[h].resize(group_index_[h].size(), 0.0);
    routes_.assign(std::size_t{1} << spec_.contexts.size(), -1.0);
  }

  // An assignment: per thing, its shelf (-1: lost) and the index of its explanation there.
  struct Choice {
    int shelf = -1;
    std::size_t cause = 0;
  };
  struct Score {
    std::vector<double> features;
    double score = 0.0, route = 0.0;
  };

  Score evaluate(const std::vector<Choice>& a) {
    Totals sum = empty_totals();
    for (std::size_t t = 0; t < things_.size(); ++t)
      if (a[t].shelf >= 0) {
        add(sum, cause_of(t, a[t]), 1);
        sum.visited |= 1U << a[t].shelf;
      }
    return score(sum);
  }

  // The best score and route over every assignment, and how many assignments reach them.
  struct Best {
    Score score;
    std::size_t ties = 0, assignments = 0;
    std::vector<std::vector<Choice>> tied;  // the assignments that reach it
    std::string key;  // the smallest sequence key among them (their shortest routes)
  };
  Best search() {
    Best best;
    best.score.score = -std::numeric_limits<double>::infinity();
    std::vector<Choice> a(things_.size());
    std::set<std::pair<int, std::size_t>> ranks_on_shelf;  // (report rank, shelf) placed
    Totals sum = empty_totals();
    enumerate(0, a, ranks_on_shelf, sum, best);
    for (const auto& t : best.tied) {
      const std::string k = smallest_key(t);
      if (best.key.empty() || k < best.key) best.key = k;
    }
    return best;
  }

  // The assignment a diagnosis's answer stands for; false when it explains something twice,
  // misses a fact seen, or names an explanation the oracle does not have.
  bool assignment_of(const Hypothesis& h, std::vector<Choice>& a) const {
    a.assign(things_.size(), Choice{});
    std::vector<char> explained(things_.size(), 0);
    for (const DiagnosedAction& act : h.actions) {
      if (act.produces.empty()) continue;  // a visit
      const int c = shelf(act.context);
      if (c < 0) return false;
      bool found = false;
      for (std::size_t t = 0; t < things_.size() && !found; ++t) {
        if (things_[t].seen_at >= 0 && things_[t].seen_at != c) continue;
        const auto& cs = things_[t].cause[static_cast<std::size_t>(c)];
        for (std::size_t k = 0; k < cs.size(); ++k)
          if (cs[k].action == act.action && cs[k].produces == act.produces && !explained[t]) {
            explained[t] = 1;
            a[t] = Choice{c, k};
            found = true;
            break;
          }
      }
      if (!found) return false;
    }
    for (std::size_t t = 0; t < things_.size(); ++t)
      if (things_[t].seen_at >= 0 && !explained[t]) return false;
    return true;
  }

  const std::vector<Thing>& things() const { return things_; }
  std::size_t leaves() const {
    std::size_t n = 1;
    for (const Thing& t : things_) {
      std::size_t k = t.seen_at >= 0 ? 0 : 1;
      for (const auto& cs : t.cause) k += cs.size();
      n *= std::max<std::size_t>(k, 1);
    }
    return n;
  }

 private:
  // The running sums of an assignment: per feature its count (or prior, support), per
  // distribution feature its count per group, and the shelves visited.
  struct Totals {
    std::vector<double> features;
    std::vector<std::vector<double>> count;
    unsigned visited = 0;
  };
  Totals empty_totals() const {
    Totals s;
    s.features.assign(spec_.scoring.size(), 0.0);
    for (std::size_t h = 0; h < spec_.scoring.size(); ++h)
      s.count.emplace_back(group_index_[h].size(), 0.0);
    s.visited = must_visit_;
    return s;
  }
  const Cause& cause_of(std::size_t t, const Choice& c) const {
    return things_[t].cause[static_cast<std::size_t>(c.shelf)][c.cause];
  }
  static void add(Totals& s, const Cause& c, int sign) {
    for (std::size_t h = 0; h < c.adds.size(); ++h) {
      s.features[h] += sign * c.adds[h];
      for (const int g : c.groups[h]) s.count[h][static_cast<std::size_t>(g)] += sign;
    }
  }
  Score score(const Totals& sum) {
    Score s;
    s.features = sum.features;
    for (std::size_t h = 0; h < spec_.scoring.size(); ++h) {
      if (spec_.scoring[h].kind == ScoringFeature::Kind::kDistribution)
        for (std::size_t g = 0; g < reported_[h].size(); ++g)
          s.features[h] += std::abs(sum.count[h][g] - reported_[h][g]);
      s.score += spec_.scoring[h].weight * s.features[h];
    }
    s.route = route(sum.visited);
    return s;
  }

  int group_id(std::size_t h, const std::string& g) {
    const auto [it, fresh] =
        group_index_[h].try_emplace(g, static_cast<int>(group_index_[h].size()));
    return it->second;
  }
  void annotate(Cause& c) {
    const std::size_t nh = spec_.scoring.size();
    c.adds.assign(nh, 0.0);
    c.groups.assign(nh, {});
    for (std::size_t h = 0; h < nh; ++h) {
      const ScoringFeature& f = spec_.scoring[h];
      switch (f.kind) {
        case ScoringFeature::Kind::kCount:
          c.adds[h] = std::any_of(f.patterns.begin(), f.patterns.end(),
                                  [&](const Term& p) {
                                    Bindings b;
                                    return match(p, c.action, b);
                                  })
                          ? 1.0
                          : 0.0;
          break;
        case ScoringFeature::Kind::kDistribution:
          for (const Term& p : c.produces)
            if (const std::string g = group(h, p); !g.empty())
              c.groups[h].push_back(group_id(h, g));
          break;
        case ScoringFeature::Kind::kPrior:
          c.adds[h] = c.prior;
          break;
        case ScoringFeature::Kind::kSupport:
          c.adds[h] = c.support;
          break;
      }
    }
  }

  int shelf(const std::string& id) const {
    for (std::size_t i = 0; i < spec_.contexts.size(); ++i)
      if (spec_.contexts[i] == id) return static_cast<int>(i);
    return -1;
  }

  Term seen_fact(const std::string& item, const std::string& at) const {
    Bindings b;
    b.bind(shelf_var_, Term(at));
    b.bind(item_var_, Term(item));
    return substitute(*spec_.observes, b);
  }

  // The group of `fact` under distribution feature h: the value of its pattern's first
  // variable, "*" when it has none, "" when the fact does not match.
  std::string group(std::size_t h, const Term& fact) const {
    const Term& pattern = spec_.scoring[h].patterns.front();
    Bindings b;
    if (!match(pattern, fact, b)) return {};
    const auto vars = variables_of(pattern);
    if (vars.empty()) return "*";
    const Term* v = b.find(vars.front());
    return v ? v->str() : std::string{};
  }

  // The rules that produce `item` at shelf c, as the domain states them.
  std::vector<Cause> causes(const std::string& item, int c) const {
    const Term fact = seen_fact(item, spec_.contexts[static_cast<std::size_t>(c)]);
    std::vector<Cause> out;
    for (const DiagnosisRule& r : spec_.rules)
      for (const Term& produced : r.produces) {
        Bindings b;
        b.bind(shelf_var_, Term(spec_.contexts[static_cast<std::size_t>(c)]));
        if (!match(produced, fact, b)) continue;
        for (const Bindings& s : kb_.all_solutions(r.requires_, r.unless, b)) {
          Cause k;
          k.action = substitute(r.action, s);
          if (!k.action.is_ground()) continue;
          for (const Term& p : r.produces)
            if (Term g = substitute(p, s); g.is_ground()) k.produces.push_back(std::move(g));
          k.prior = r.prior;
          for (const Term& f : r.supported_by) k.support += kb_.holds(f, s) ? 1 : 0;
          if (std::none_of(out.begin(), out.end(),
                           [&](const Cause& x) { return x.action == k.action; }))
            out.push_back(std::move(k));
        }
      }
    return out;
  }

  // The agent's shortest route from its origin through the shelves of `mask`, the current one
  // last: every order, each set once.
  // The smallest sequence key of an assignment over the orders of its visits whose route is
  // its shortest: each visit's "visit@shelf " and then, in time order, its actions
  // ("action@shelf "), those at a shelf seen in the order of the report.
  std::string smallest_key(const std::vector<Choice>& a) {
    unsigned mask = must_visit_;
    for (const Choice& c : a)
      if (c.shelf >= 0) mask |= 1U << c.shelf;
    const double shortest = route(mask);
    std::vector<std::string> segment(spec_.contexts.size());
    std::vector<int> order;
    for (std::size_t c = 0; c < spec_.contexts.size(); ++c) {
      if (!((mask >> c) & 1U)) continue;
      if (static_cast<int>(c) != current_) order.push_back(static_cast<int>(c));
      Bindings b;
      b.bind(shelf_var_, Term(spec_.contexts[c]));
      segment[c] = substitute(*spec_.visit, b).str() + "@" + spec_.contexts[c] + " ";
      std::vector<std::pair<std::pair<int, std::string>, std::string>> acts;
      for (std::size_t t = 0; t < things_.size(); ++t)
        if (a[t].shelf == static_cast<int>(c))
          acts.push_back({{things_[t].rank, things_[t].item},
                          cause_of(t, a[t]).action.str() + "@" + spec_.contexts[c] + " "});
      std::sort(acts.begin(), acts.end());
      for (const auto& [rank, token] : acts) segment[c] += token;
    }
    std::string best;
    bool have = false;
    do {
      std::vector<int> walk = order;
      if (current_ >= 0 && ((mask >> current_) & 1U)) walk.push_back(current_);
      if (walk_length(walk) > shortest + kEps) continue;
      std::string k;
      for (const int c : walk) k += segment[static_cast<std::size_t>(c)];
      if (!have || k < best) best = k;
      have = true;
    } while (std::next_permutation(order.begin(), order.end()));
    return best;
  }

  double walk_length(const std::vector<int>& walk) const {
    double r = 0.0;
    std::string at = spec_.origin.value_or("");
    for (const int c : walk) {
      const std::string& next = spec_.contexts[static_cast<std::size_t>(c)];
      if (!at.empty()) r += d_.travel(at, next);
      at = next;
    }
    return r;
  }

  double route(unsigned mask) {
    if (routes_[mask] >= 0.0) return routes_[mask];
    std::vector<int> order;
    for (std::size_t c = 0; c < spec_.contexts.size(); ++c)
      if ((mask >> c) & 1U && static_cast<int>(c) != current_) order.push_back(static_cast<int>(c));
    double best = std::numeric_limits<double>::infinity();
    do {
      std::vector<int> walk = order;
      if (current_ >= 0 && ((mask >> current_) & 1U)) walk.push_back(current_);
      best = std::min(best, walk_length(walk));
    } while (std::next_permutation(order.begin(), order.end()));
    return routes_[mask] = best;
  }

  void enumerate(std::size_t t, std::vector<Choice>& a,
                 std::set<std::pair<int, std::size_t>>& ranks_on_shelf, Totals& sum, Best& best) {
    if (t == things_.size()) {
      ++best.assignments;
      const Score s = score(sum);
      const bool higher = s.score > best.score.score + kEps;
      const bool same = std::abs(s.score - best.score.score) <= kEps;
      if (higher || (same && s.route < best.score.route - kEps)) {
        best.score = s;
        best.ties = 1;
        best.tied.assign(1, a);
      } else if (same && std::abs(s.route - best.score.route) <= kEps) {
        ++best.ties;
        best.tied.push_back(a);
      }
      return;
    }
    const Thing& th = things_[t];
    if (th.seen_at < 0) {
      a[t] = Choice{};
      enumerate(t + 1, a, ranks_on_shelf, sum, best);  // lost
    }
    for (std::size_t c = 0; c < th.cause.size(); ++c) {
      if (th.cause[c].empty()) continue;
      // Two items of one report rank (the unreported ones) are never put on one shelf.
      const std::pair<int, std::size_t> key{th.rank, c};
      if (th.seen_at < 0 && !ranks_on_shelf.insert(key).second) continue;
      const unsigned visited = sum.visited;
      sum.visited |= 1U << c;
      for (std::size_t k = 0; k < th.cause[c].size(); ++k) {
        a[t] = Choice{static_cast<int>(c), k};
        add(sum, th.cause[c][k], 1);
        enumerate(t + 1, a, ranks_on_shelf, sum, best);
        add(sum, th.cause[c][k], -1);
      }
      sum.visited = visited;
      if (th.seen_at < 0) ranks_on_shelf.erase(key);
    }
  }

  const Domain& d_;
  const DiagnosisSpec& spec_;
  FactBase kb_;
  std::string shelf_var_, item_var_;
  std::vector<char> observed_;
  int current_ = -1;
  unsigned must_visit_ = 0;
  std::vector<Thing> things_;
  std::vector<std::map<std::string, int>> group_index_;  // per feature: group -> index
  std::vector<std::vector<double>> reported_;            // per feature, per group
  std::vector<double> routes_;  // per set of shelves, its shortest route (-1: not yet known)
};

// The exact method's answer on a store, checked against the oracle; its assignments counted.
std::size_t expect_oracle_agrees(const GeneratedProblem& g, const std::string& what) {
  SCOPED_TRACE(what);
  if (g.domain.diagnosis.contexts.size() > 16) {
    ADD_FAILURE() << "too many shelves for the oracle's table of routes";
    return 0;
  }
  Oracle oracle(g.domain, g.state);
  EXPECT_LE(oracle.leaves(), 5'000'000u) << "a store too big for the oracle";
  const Oracle::Best best = oracle.search();
  const DiagnosisResult dx = diagnose(g.domain, g.state);
  EXPECT_TRUE(dx.found);
  EXPECT_TRUE(dx.stats.exhausted);
  EXPECT_NEAR(dx.best.score, best.score.score, kEps);
  EXPECT_NEAR(dx.best.route, best.score.route, kEps);
  std::string key;  // the answer's sequence key, as the ranking orders ties
  for (const DiagnosedAction& act : dx.best.actions)
    key += act.action.str() + "@" + act.context + " ";
  EXPECT_EQ(key, best.key);
  std::vector<Oracle::Choice> a;
  EXPECT_TRUE(oracle.assignment_of(dx.best, a)) << "an answer the oracle cannot read";
  if (a.size() == oracle.things().size()) {
    const Oracle::Score mine = oracle.evaluate(a);
    EXPECT_EQ(mine.features, dx.best.features);
    EXPECT_NEAR(mine.score, dx.best.score, kEps);
    EXPECT_NEAR(mine.route, dx.best.route, kEps);
    for (std::size_t t = 0; t < a.size(); ++t) {
      const Thing& th = oracle.things()[t];
      if (th.seen_at >= 0) continue;
      const auto it = dx.best.placed.find(th.item);
      const bool lost =
          std::find(dx.best.lost.begin(), dx.best.lost.end(), th.item) != dx.best.lost.end();
      EXPECT_EQ(a[t].shelf < 0, lost) << th.item;
      EXPECT_EQ(it != dx.best.placed.end(), a[t].shelf >= 0) << th.item;
    }
  }
  return best.assignments;
}

class DiagnosisOracle : public ::testing::Test {
 protected:
  Domain templ_ = testing::shipped_domain("supermarket");
};

// Ten to twelve items on three to five shelves, one to four misplaced: 729 to 4,194,304
// assignments each.
const GeneratorSpec kStores[] = {
    {3, 10, 2, 1, 1, 0}, {3, 12, 3, 0, 2, 0}, {4, 10, 2, 1, 2, 0}, {4, 11, 3, 1, 1, 0},
    {4, 12, 4, 0, 2, 0}, {5, 10, 2, 0, 1, 0}, {5, 11, 1, 1, 2, 0},
};

TEST_F(DiagnosisOracle, TheExactDiagnosisIsTheBestAssignmentOnTenToTwelveItems) {
  int stores = 0;
  std::size_t assignments = 0;
  for (const GeneratorSpec& base : kStores)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      const GeneratedProblem g = testing::generated(templ_, spec);
      assignments += expect_oracle_agrees(
          g, "S=" + std::to_string(spec.shelves) + " N=" + std::to_string(spec.items) +
                 " K=" + std::to_string(spec.misplaced) + " seed=" + std::to_string(seed));
      ++stores;
    }
  RecordProperty("stores", stores);
  RecordProperty("assignments", static_cast<int>(assignments));
  EXPECT_EQ(stores, 28);
}

TEST_F(DiagnosisOracle, AgreesWithSeveralExplanationsPriorsAndUnreportedBeliefs) {
  // A second explanation of every home placement, with a prior and support; the unreported
  // items believed where they truly are (one report rank, never on one shelf together).
  int stores = 0;
  for (const GeneratorSpec& base :
       {GeneratorSpec{3, 10, 2, 2, 1, 0}, GeneratorSpec{4, 10, 2, 2, 2, 0}})
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      GeneratedProblem g = testing::generated(templ_, spec);
      DiagnosisRule stock;
      stock.action = *parse_term("stock(I)");
      stock.produces = {*parse_term("on(I,N)")};
      stock.requires_ = {*parse_term("belongs(I,N)")};
      stock.supported_by = {*parse_term("requested(I)")};
      stock.prior = 0.5;
      g.domain.diagnosis.rules.push_back(stock);
      g.domain.diagnosis.scoring.push_back({"prior", ScoringFeature::Kind::kPrior, {}, 1.0});
      g.domain.diagnosis.scoring.push_back({"support", ScoringFeature::Kind::kSupport, {}, 0.25});
      for (const auto& r : g.state.requests) g.state.facts.push_back(Term("requested", {Term(r)}));
      g.state.beliefs = g.state.report;
      std::set<std::string> reported;
      for (const auto& p : g.state.report) reported.insert(p.item);
      for (const auto& p : g.truth)
        if (!reported.count(p.item)) g.state.beliefs.push_back(p);
      expect_oracle_agrees(
          g, "stock, S=" + std::to_string(spec.shelves) + " seed " + std::to_string(seed));
      ++stores;
    }
  EXPECT_EQ(stores, 6);
}

TEST_F(DiagnosisOracle, AgreesWithOtherWeights) {
  // The scoring's weights drawn per store (misplacing from free to dear, the distribution from
  // mild to strict, placing from cheap to rewarding): stores where the first assignment the
  // branch and bound reaches is not the best, so that its bounds and cuts decide the answer.
  int stores = 0;
  std::size_t expanded = 0;
  for (const GeneratorSpec& base : kStores)
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      GeneratorSpec spec = base;
      spec.seed = seed;
      GeneratedProblem g = testing::generated(templ_, spec);
      const double misplace[] = {0.0, -0.5, -2.0, -3.0}, distribution[] = {-0.5, -1.5, -3.0},
                   placed[] = {0.5, 1.0, 2.0};
      const std::uint64_t k = seed * 7 + static_cast<std::uint64_t>(spec.shelves * 3 + spec.items);
      auto& scoring = g.domain.diagnosis.scoring;
      ASSERT_EQ(scoring.size(), 3u);
      scoring[0].weight = misplace[k % 4];
      scoring[1].weight = distribution[(k / 4) % 3];
      scoring[2].weight = placed[(k / 12) % 3];
      expect_oracle_agrees(
          g, "weights " + std::to_string(scoring[0].weight) + " " +
                 std::to_string(scoring[1].weight) + " " + std::to_string(scoring[2].weight) +
                 ", S=" + std::to_string(spec.shelves) + " N=" + std::to_string(spec.items) +
                 " seed " + std::to_string(seed));
      expanded += diagnose(g.domain, g.state).stats.expanded;
      ++stores;
    }
  RecordProperty("expanded", static_cast<int>(expanded));
  EXPECT_EQ(stores, 14);
}

}  // namespace
}  // namespace situate
