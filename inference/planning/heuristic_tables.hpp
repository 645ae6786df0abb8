#pragma once
// The admissible heuristic's tables (inference/planning/heuristic.hpp), each built once per
// grounded task by a function of its own. What each bound means, and why it is admissible, is
// at AdmissibleHeuristic::evaluate (heuristic.cpp); the numbers (1)-(4) are its parts. Tables
// per place are dense arrays over PlaceId::index() (those over two places: [a * places + b]);
// tables per entry are indexed by EntryId.
#include <cstdint>
#include <vector>

#include "inference/planning/cost.hpp"
#include "inference/planning/ids.hpp"
#include "inference/planning/task.hpp"

namespace situate::planning {

// (3): an unused entry at a known place whose every possible grounding requires a carried fact
// of its own.
struct Dropoff {
  EntryId entry;
  PlaceId at;                   // its place D
  std::vector<FactId> carried;  // its facts C
  Cost own = 0;                 // carry x its cheapest time, rounded down
  Cost from_pickup = 0;         // carry x the shortest move time from a pickup's place to D
  PlaceId pickup_at;            // the pickups' one place, or none
  // (2d), with pickup_at known: d(D, P) and d(D, P) + d(P, D), 0 where P is D.
  Cost out = 0, round_trip = 0;
};

// (2d): a place where several drop-offs are done, and which of the drop-offs they are.
struct Sink {
  PlaceId at;
  std::vector<std::size_t> dropoffs;
};

// (2c): the one place every drop-off's pickup is done at, and the mixed radix that codes the
// deliveries owed per place.
struct Depot {
  PlaceId at;                         // none: no depot, or its program would be too large
  std::vector<int> marker;            // per place, the digit meaning "an arrival only"
  std::vector<std::uint64_t> stride;  // per place, its digit's weight
};

// T(L) of (2b): which entries take an arm, how many arms each can free, and whether T applies.
struct ArmUse {
  IdVector<EntryId, char> pickup;
  IdVector<EntryId, int> frees;
  bool trips = false;
};

// A grounding's base cost without travel: time + risk_weight x -ln(success).
double own_cost(const Task& t, const GroundOp& op);

// The groundings that can ever be done: by before(o), the entries that must precede o.
IdVector<OpId, char> possible_ops(const Task& t);

// (1): per entry, the cheapest own cost of its possible groundings (kInfinite: none).
IdVector<EntryId, Cost> cheapest_steps(const Task& t, const IdVector<OpId, char>& possible);

// (2a): per entry, the one place all its possible groundings are done at, or none.
IdVector<EntryId, PlaceId> required_places(const Task& t, const IdVector<OpId, char>& possible);

// (2a): per place, the cheapest possible move into it from anywhere (kInfinite: none).
std::vector<Cost> cheapest_arrivals(const Task& t, const IdVector<OpId, char>& possible);

// (4): per entry, the one non-repeatable entry all its possible groundings come right after.
IdVector<EntryId, EntryId> required_predecessors(const Task& t,
                                                 const IdVector<OpId, char>& possible);

// Per entry, where it can only be done: its own place, or that of its required predecessor.
IdVector<EntryId, PlaceId> entry_places(const IdVector<EntryId, PlaceId>& required,
                                        const IdVector<EntryId, EntryId>& after);

// (2b): d(a, b), the cheapest base cost from a to b by the bag's moves (the diagonal: the
// cheapest round trip).
std::vector<Cost> move_distances(const Task& t);

// (3): carry x the shortest move time from a to b (0 from a place to itself).
std::vector<Cost> carry_times(const Task& t);

// (2b): the pickups and what each entry frees, over the possible groundings.
ArmUse arm_use(const Task& t, const IdVector<OpId, char>& possible);

// (3): the drop-offs whose facts no other drop-off shares and only they delete, with their
// pickups' place and carrying.
std::vector<Dropoff> dropoffs(const Task& t, const IdVector<OpId, char>& possible,
                              const IdVector<EntryId, PlaceId>& places,
                              const std::vector<Cost>& carry_time);

// (2c), (2d): M, the carried-or-free facts at the start when no possible grounding adds more
// of them than it deletes among its preconditions (0: unbounded, or no drop-offs).
int carrying_capacity(const Task& t, const IdVector<OpId, char>& possible,
                      const std::vector<Dropoff>& dropoffs);

// (2d): the places where two or more drop-offs with a known pickup place are done; it sets
// those drop-offs' out and round_trip.
std::vector<Sink> sinks(std::vector<Dropoff>& dropoffs, const std::vector<Cost>& dist,
                        std::size_t places, int capacity);

// (2c): the depot and its code, when every drop-off's pickup is at one place and the program
// stays small.
Depot depot(std::size_t places, const std::vector<Dropoff>& dropoffs, int capacity);

// (2b): per place, the cheapest move to where the robot already is (no travel).
std::vector<Cost> stays(const Task& t);

// (2b): whether the most arrivals any state can owe are few enough for the cheapest walk
// rather than the flow.
bool walk_fits(const Task& t, const ArmUse& arms, const IdVector<EntryId, PlaceId>& places);

}  // namespace situate::planning
