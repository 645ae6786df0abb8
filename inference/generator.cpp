#include "inference/generator.hpp"

#include <algorithm>
#include <random>

namespace situate {

namespace {

// Draws through the engine's raw output only: std::mt19937_64 is the same everywhere, the
// standard distributions are not.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, n) for n >= 1 (modulo bias is negligible for the small n used here).
  int below(int n) { return static_cast<int>(engine_() % static_cast<std::uint64_t>(n)); }
  template <class T>
  void shuffle(std::vector<T>& v) {  // Fisher-Yates
    for (std::size_t i = v.size(); i > 1; --i)
      std::swap(v[i - 1], v[static_cast<std::size_t>(below(static_cast<int>(i)))]);
  }

 private:
  std::mt19937_64 engine_;
};

std::string shelf_id(int i) {
  return "shelf" + std::to_string(i + 1);
}
std::string item_id(int i) {
  return "item" + std::to_string(i + 1);
}

constexpr int kShelvesPerAisle = 4;

Error bad_spec(std::string message) {
  return Error{"", "", "generator: " + std::move(message)};
}

// The store: shelves, categories, items, customer and warehouse; the template's knowledge.
Domain make_store(const Domain& templ, int shelves, int items, Rng& rng) {
  Domain d = templ;
  d.name = "supermarket-generated";
  d.description = "A generated supermarket: " + std::to_string(shelves) + " shelves, " +
                  std::to_string(items) + " items (inference/generator.hpp).";
  d.locations.clear();
  d.travel_costs.clear();
  d.categories.clear();
  d.items.clear();
  d.facts.clear();
  // Shelves along aisles two metres apart, one metre between neighbours; the customer point at
  // the head of the first aisle, the warehouse at its far end (S = 3 gives the paper's line).
  d.locations.push_back({"customer", Eigen::Vector2d(0.0, 0.0)});
  for (int i = 0; i < shelves; ++i) {
    const int aisle = i / kShelvesPerAisle;  // whole aisles
    d.locations.push_back({shelf_id(i), Eigen::Vector2d(1.0 + i % kShelvesPerAisle, 2.0 * aisle)});
  }
  d.locations.push_back(
      {"warehouse", Eigen::Vector2d(1.0 + std::min(shelves, kShelvesPerAisle), 0.0)});
  for (int i = 0; i < shelves; ++i)
    d.categories.push_back({"category" + std::to_string(i + 1), shelf_id(i)});
  for (int j = 0; j < items; ++j) {
    Item it;
    it.id = item_id(j);
    it.category = d.categories[static_cast<std::size_t>(j % shelves)].id;
    it.attributes["grasp_success"] = 0.15 + 0.05 * rng.below(17);  // 0.15 .. 0.95
    d.items.push_back(std::move(it));
  }
  d.catalogue.clear();
  for (const auto& it : d.items) d.catalogue.push_back(it.id);
  d.robot.home = "customer";
  d.diagnosis.contexts.clear();
  for (int i = 0; i < shelves; ++i) d.diagnosis.contexts.push_back(shelf_id(i));
  d.diagnosis.origin = "warehouse";
  return d;
}

}  // namespace

Result<GeneratedProblem> generate_supermarket(const Domain& templ, const GeneratorSpec& spec) {
  const int S = spec.shelves, N = spec.items, K = spec.misplaced, U = spec.unreported,
            R = spec.requests;
  if (S < 1 || N < 1 || R < 1) return bad_spec("shelves, items and requests must be positive");
  if (K < 0 || U < 0) return bad_spec("misplaced and unreported must not be negative");
  if (K + U > N) return bad_spec("misplaced + unreported exceeds the items");
  if (R > N - U) return bad_spec("more requests than reported items");
  if (K > 0 && S < 2) return bad_spec("an item can only be misplaced with two shelves or more");
  if (spec.restock < 0) return bad_spec("restock must not be negative");

  Rng rng(spec.seed);
  GeneratedProblem out;
  out.domain = make_store(templ, S, N, rng);
  auto home = [&](int j) { return j % S; };

  // Which items are unreported, which misplaced: a shuffle of all of them.
  std::vector<int> order(static_cast<std::size_t>(N));
  for (int j = 0; j < N; ++j) order[static_cast<std::size_t>(j)] = j;
  rng.shuffle(order);
  std::vector<int> where(static_cast<std::size_t>(N));  // true shelf of each item
  std::vector<bool> reported(static_cast<std::size_t>(N), true);
  for (int k = 0; k < N; ++k) {
    const int j = order[static_cast<std::size_t>(k)];
    int shelf = home(j);
    if (k < U) {
      reported[static_cast<std::size_t>(j)] = false;
      shelf = rng.below(S);
    } else if (k < U + K) {
      shelf = (home(j) + 1 + rng.below(S - 1)) % S;  // any shelf but its own
    }
    where[static_cast<std::size_t>(j)] = shelf;
  }

  // The report, shelf by shelf as the assistant walked it; every item at its home shelf.
  for (int s = 0; s < S; ++s)
    for (int j = 0; j < N; ++j)
      if (reported[static_cast<std::size_t>(j)] && home(j) == s)
        out.state.report.push_back({item_id(j), shelf_id(s)});
  for (int j = 0; j < N; ++j)
    out.truth.push_back({item_id(j), shelf_id(where[static_cast<std::size_t>(j)])});

  // Requests: a misplaced item first (if any), then other reported items.
  std::vector<int> pool;
  for (int k = U; k < N; ++k) pool.push_back(order[static_cast<std::size_t>(k)]);
  int first = pool.front();  // a misplaced one when K > 0 (they lead the pool)
  if (K == 0) first = pool[static_cast<std::size_t>(rng.below(static_cast<int>(pool.size())))];
  pool.erase(std::find(pool.begin(), pool.end(), first));
  rng.shuffle(pool);
  out.state.requests.push_back(item_id(first));
  for (int r = 1; r < R; ++r)
    out.state.requests.push_back(item_id(pool[static_cast<std::size_t>(r - 1)]));

  // The robot went for the first request where it was reported and sees what is really there.
  const int at = home(first);
  out.state.robot_at = shelf_id(at);
  Observation obs;
  obs.at = shelf_id(at);
  for (int j = 0; j < N; ++j)
    if (where[static_cast<std::size_t>(j)] == at) obs.seen.push_back(Term(item_id(j)));
  out.state.observations.push_back(std::move(obs));
  // The warehouse stock is drawn last, so that W does not change the rest of the problem.
  for (int j = N; j < N + spec.restock; ++j) {
    Item it;
    it.id = item_id(j);
    it.category = out.domain.categories[static_cast<std::size_t>(j % S)].id;
    it.attributes["grasp_success"] = 0.15 + 0.05 * rng.below(17);
    out.domain.items.push_back(std::move(it));
    out.domain.catalogue.push_back(item_id(j));
    out.state.facts.push_back(Term("believed_at", {Term(item_id(j)), Term("warehouse")}));
    out.truth.push_back({item_id(j), "warehouse"});
  }
  return out;
}

PlanProblem restock_problem(const GeneratedProblem& store) {
  PlanProblem out;
  out.domain = store.domain;
  out.facts = out.domain.static_facts();
  out.robot_at = "warehouse";
  out.facts.add(Term("robot_at", {Term(out.robot_at)}));
  for (const auto& f : store.state.facts) {
    out.facts.add(f);
    if (f.functor != "believed_at" || f.args.size() != 2 || f.args[1].str() != "warehouse")
      continue;
    const std::string item = f.args[0].str();
    const std::string home = out.domain.home_of(item);
    if (home.empty() || home == "warehouse") continue;
    out.goals.push_back(
        GoalAction{Term("rearrange", {Term(item), Term(home)}), item, 0.0, "restock"});
  }
  return out;
}

Result<PlanProblem> plan_problem(const Domain& templ, const PlanProblemSpec& spec) {
  const int S = spec.shelves, N = spec.items, G = spec.goals;
  if (S < 1 || N < 1 || G < 0 || G > N)
    return bad_spec("plan problem: need shelves, items >= 1 and 0 <= goals <= items");
  Rng rng(spec.seed);
  PlanProblem out;
  out.domain = make_store(templ, S, N, rng);
  const Domain& d = out.domain;
  out.facts = d.static_facts();
  auto bonus = [&](const char* name) {
    auto it = d.decision.bonuses.find(name);
    return it == d.decision.bonuses.end() ? 0.0 : it->second;
  };

  std::vector<int> items(static_cast<std::size_t>(N));
  for (int j = 0; j < N; ++j) items[static_cast<std::size_t>(j)] = j;
  rng.shuffle(items);
  for (int g = 0; g < G; ++g) {
    const std::string item = item_id(items[static_cast<std::size_t>(g)]);
    const int from = rng.below(S);
    out.facts.add(Term("believed_at", {Term(item), Term(shelf_id(from))}));
    const bool bring = S < 2 || rng.below(2) == 0;
    if (bring) {
      out.facts.add(Term("requested", {Term(item)}));
      out.goals.push_back(GoalAction{Term("bring", {Term(item), Term(shelf_id(from))}), item,
                                     bonus("beta"), "generated"});
    } else {
      const int to = (from + 1 + rng.below(S - 1)) % S;
      out.goals.push_back(GoalAction{Term("rearrange", {Term(item), Term(shelf_id(to))}), item,
                                     bonus("gamma"), "generated"});
    }
  }
  const auto& locs = d.locations;
  out.robot_at = locs[static_cast<std::size_t>(rng.below(static_cast<int>(locs.size())))].id;
  out.facts.add(Term("robot_at", {Term(out.robot_at)}));
  return out;
}

}  // namespace situate
