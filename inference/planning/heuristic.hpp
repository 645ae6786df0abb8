#pragma once
// The planner's heuristic: an admissible and consistent lower bound on the cost still to pay
// from a state (steps owed, the moves they need, the trips the arms' capacity forces, carrying).
// Its tables are built once per grounded task (heuristic_tables.hpp, a builder each); its caches
// and scratch memory are its own and bounded (memory_bytes). The argument is at evaluate, in
// heuristic.cpp; tests/inference/planning_heuristic_test.cpp checks it on many problems.
#include <cstdint>
#include <string>
#include <vector>

#include "inference/memo.hpp"
#include "inference/planning/cost.hpp"
#include "inference/planning/evaluator.hpp"
#include "inference/planning/heuristic_tables.hpp"
#include "inference/planning/state_space.hpp"
#include "inference/planning/task.hpp"

namespace situate::planning {

class AdmissibleHeuristic final : public Evaluator {
 public:
  AdmissibleHeuristic(const Task& t, const StateSpace& space);

  // h(s); kInfinite for a dead end (no plan from s). Not thread-safe: it uses its scratch.
  Cost evaluate(const State& s) const override;
  // Its caches and scratch, counted in the searches' memory.
  std::size_t memory_bytes() const override;

 private:
  static constexpr Cost kSlack = 16;  // micro-units, see evaluate

  // Reused by every evaluation: what one call needs, reset by it.
  struct Scratch {
    std::vector<char> need;
    std::vector<int> visits, pickups, frees_at, digits;
    std::string key;
    std::vector<Cost> walk, savings;
  };

  Cost transport(std::size_t r, const std::vector<int>& n) const;
  Cost depot_tour(const State& s, std::size_t r, const std::vector<int>& n) const;
  Cost tour(std::vector<int>& dg, std::uint64_t code, std::size_t cur, int load) const;
  Cost sink_trips(const State& s, std::size_t r) const;
  // d(a, b) for a walk's legs: 0 from a place to itself (no move), else d.
  Cost leg(std::size_t a, std::size_t b) const { return a == b ? 0 : dist_[a * nl_ + b]; }

  // The tables per place (min_in_, stay_, marker_, stride_, dist_, carry_time_, and the scratch)
  // are dense arrays over PlaceId::index(), as the transport bounds and the tour's mixed-radix
  // code need; the tables per entry are indexed by EntryId.
  const Task& t_;
  const StateSpace& space_;
  std::size_t nf_;
  std::size_t nl_ = 0;
  IdVector<EntryId, Cost> fixed_;
  IdVector<EntryId, PlaceId> required_;  // the one place every grounding is done at, or none
  std::vector<Cost> min_in_;
  IdVector<EntryId, EntryId> after_;   // see evaluate: the dead-end test
  IdVector<EntryId, PlaceId> loc_;     // where an entry can only be done, or none
  std::vector<Cost> dist_;             // [a * places + b]: d(a, b), (2b)
  std::vector<Cost> carry_time_;       // [a * places + b]: carry x shortest move time, (3)
  IdVector<EntryId, char> pickup_;     // entries that take an arm
  IdVector<EntryId, int> frees_;       // arms an entry can free
  std::vector<Dropoff> dropoffs_;      // (3)
  bool trips_ = false;                 // T(L) applies
  bool walk_ = false;                  // (2b) by the walk rather than the flow
  std::vector<Cost> stay_;             // a move to where the robot is, per place
  PlaceId depot_;                      // (2c): the one pickup place, or none
  int capacity_ = 0;                   // (2c) and (2d): M, 0 when unbounded
  std::vector<Sink> sinks_;            // (2d)
  std::vector<int> marker_;            // (2c): per place, the digit meaning "an arrival only"
  std::vector<std::uint64_t> stride_;  // (2c): mixed radix of the owed digits
  bool strong_ = false;                // (2b) and (3) apply
  mutable Scratch scratch_;
  mutable Memo<Cost> tour_memo_{std::size_t{1} << 20};        // (2c), emptied when full
  mutable Memo<Cost> transport_cache_{std::size_t{1} << 18};  // (2b) by (r, n), emptied when full
};

}  // namespace situate::planning
