// The planner's heuristic on its own (inference/planning/heuristic.hpp), on the paper's
// planning problem grounded as the planner grounds it: zero at every goal, never above the cost
// still to pay along an optimal plan, consistent on every step of it, infinite at a dead end
// (a grasp that can no longer come right after its search).
#include <gtest/gtest.h>

#include "inference/decision.hpp"
#include "inference/planning/grounder.hpp"
#include "inference/planning/heuristic.hpp"
#include "inference/planning/search.hpp"
#include "inference/planning/state_space.hpp"
#include "tests/support/paths.hpp"

namespace situate::planning {
namespace {

// The paper's first cycle: bring the soda from shelf2 and put the soup back, the robot at shelf1.
struct PaperTask {
  Domain domain = testing::shipped_domain("supermarket");
  Task task;
  PaperTask() {
    FactBase facts = domain.static_facts();
    for (const auto& [item, at] : std::vector<std::pair<std::string, std::string>>{
             {"soup", "shelf1"}, {"beer", "shelf1"}, {"soda", "shelf2"}, {"biscuits", "shelf3"}})
      facts.add(Term("believed_at", {Term(item), Term(at)}));
    const std::vector<GoalAction> goals{
        {Term("rearrange", {Term("soup"), Term("shelf2")}), "soup", 4, ""},
        {Term("bring", {Term("soda"), Term("shelf2")}), "soda", 10, ""}};
    const std::string err = ground_task(domain, facts, "shelf1", goals, task);
    if (!err.empty()) throw std::runtime_error(err);
  }
};

const GroundOp* op_labelled(const Task& t, const StateSpace& sp, const State& s,
                            const std::string& label) {
  for (const auto& op : t.ops)
    if (t.bag[op.entry].label == label && sp.applicable(s, op)) return &op;
  return nullptr;
}

TEST(AdmissibleHeuristic, ZeroAtTheGoalAndConsistentAlongAnOptimalPlan) {
  const PaperTask p;
  const StateSpace space(p.task);
  const AdmissibleHeuristic h(p.task, space);
  StopCondition none;
  StopCheck stop(none);
  Search search(space, astar(h), SearchLimits{100000}, stop);
  StageStats stats;
  const NodeId goal = search.search(stats);
  ASSERT_TRUE(goal.valid());
  const auto& nodes = search.nodes();
  const Cost optimal = nodes[goal].g;
  EXPECT_EQ(h.evaluate(search.state(goal)), 0);
  EXPECT_GT(h.evaluate(space.initial()), 0);
  EXPECT_LE(h.evaluate(space.initial()), optimal);
  // Walk the plan from the start: h(s) <= cost still to pay, and h(s) <= c(s, s') + h(s').
  std::vector<NodeId> path;
  for (NodeId id = goal; nodes[id].parent.valid(); id = nodes[id].parent) path.push_back(id);
  std::reverse(path.begin(), path.end());
  State s = space.initial();
  Cost g = 0;
  for (const auto id : path) {
    const GroundOp& op = p.task.ops[nodes[id].op];
    const Cost step = space.cost(s, op).first;
    const State next = space.apply(s, op);
    EXPECT_LE(h.evaluate(s), optimal - g);
    EXPECT_LE(h.evaluate(s), step + h.evaluate(next));
    g += step;
    s = next;
  }
  EXPECT_EQ(g, optimal);
  EXPECT_TRUE(space.goal(s));
}

TEST(AdmissibleHeuristic, ADeadEndIsInfinite) {
  const PaperTask p;
  const StateSpace space(p.task);
  const AdmissibleHeuristic h(p.task, space);
  // search(soup) at shelf1, then a move: grasp(soup) may only come right after the search,
  // which cannot be done again.
  State s = space.initial();
  const GroundOp* search = op_labelled(p.task, space, s, "search(soup)");
  ASSERT_NE(search, nullptr);
  s = space.apply(s, *search);
  EXPECT_LT(h.evaluate(s), kInfinite);
  const GroundOp* away = op_labelled(p.task, space, s, "move(shelf2)");
  ASSERT_NE(away, nullptr);
  s = space.apply(s, *away);
  EXPECT_EQ(h.evaluate(s), kInfinite);
}

}  // namespace
}  // namespace situate::planning
