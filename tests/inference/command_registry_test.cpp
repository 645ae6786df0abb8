// The commands a task may give in a domain: the domain's primitives by their own names, the
// usual skills, the domain's skills and the inference commands; a task that asks for what the
// domain cannot do is refused with the task file's JSON pointer. And a primitive applied to
// facts outside the planner (primitive_effects.hpp).
#include "inference/task/command_registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "inference/primitive_effects.hpp"
#include "schemas/task_io.hpp"
#include "tests/support/paths.hpp"

namespace situate {
namespace {

using ::testing::HasSubstr;

TEST(CommandRegistry, TheDomainsWordsFirst) {
  const Domain d = testing::shipped_domain("supermarket");
  const CommandRegistry r = CommandRegistry::for_domain(d);
  ASSERT_TRUE(r.find("release", 1));
  EXPECT_EQ(r.find("release", 1)->kind, CommandKind::kPrimitive);  // the primitive hides the skill
  EXPECT_TRUE(r.find("release", 2));                               // all its parameters
  EXPECT_EQ(r.find("navigate", 1)->kind, CommandKind::kUsualSkill);
  EXPECT_EQ(r.find("perceive", 0)->kind, CommandKind::kUsualSkill);
  EXPECT_EQ(r.find("plan", 0)->kind, CommandKind::kInference);
  EXPECT_FALSE(r.find("restock", 1));
  EXPECT_FALSE(r.find("move", 2));
  const Domain p = testing::shipped_domain("puddle");
  EXPECT_EQ(CommandRegistry::for_domain(p).find("sweep", 1)->kind, CommandKind::kPrimitive);
  EXPECT_FALSE(CommandRegistry::for_domain(p).find("search", 1));
}

TEST(CommandRegistry, ATaskTheDomainCannotPerformIsRefused) {
  const Domain puddle = testing::shipped_domain("puddle");
  auto task = load_task_file(testing::source_path("inference/domains/supermarket/task.json"));
  ASSERT_TRUE(task) << task.error().str();
  const auto e = check_task_against_domain(*task, puddle, "task.json");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->source, "task.json");
  EXPECT_EQ(e->pointer, "/tasks/1/situations/2/do");  // fetch_item/look: the puddle cannot search
  EXPECT_THAT(e->message, HasSubstr("search/1"));
  const Domain supermarket = testing::shipped_domain("supermarket");
  EXPECT_FALSE(check_task_against_domain(*task, supermarket, "task.json"));
  auto home = load_task_file(testing::source_path("inference/domains/puddle/task.json"));
  ASSERT_TRUE(home) << home.error().str();
  EXPECT_FALSE(check_task_against_domain(*home, puddle, "task.json"));
}

TEST(CommandRegistry, APlanSituationsGoalsAreGoalActions) {
  const Domain d = testing::shipped_domain("supermarket");
  auto task = load_task_file(testing::source_path("inference/domains/supermarket/task.json"));
  ASSERT_TRUE(task);
  for (auto& t : task->tasks)
    for (auto& s : t.situations)
      if (!s.goals.empty()) s.goals[0] = *parse_term("tidy(I,H)");
  const auto e = check_task_against_domain(*task, d, "task.json");
  ASSERT_TRUE(e);
  EXPECT_THAT(e->pointer, HasSubstr("/goals/0"));
  EXPECT_THAT(e->message, HasSubstr("tidy(I,H)"));
}

TEST(PrimitiveEffects, BindApplyAndChange) {
  const Domain d = testing::shipped_domain("puddle");
  const PrimitiveSchema& take = *d.primitive("take");
  auto b = bind_primitive(take, *parse_term("take(broom)"));
  ASSERT_TRUE(b);
  FactBase kb = d.static_facts();
  kb.add(*parse_term("free(left)"));
  EXPECT_FALSE(primitive_applies(take, kb, *b, "door"));  // the broom is in the closet
  auto applied = primitive_applies(take, kb, *b, "closet");
  ASSERT_TRUE(applied);
  const FactBase statics = d.static_facts();
  std::vector<Term> facts(statics.facts().begin(), statics.facts().end());
  const FactChange c = apply_effects(take, *applied, facts);
  // stored(broom,closet) goes; holding and free are the robot state's own, never listed.
  EXPECT_EQ(c.deleted, (std::vector<Term>{*parse_term("stored(broom,closet)")}));
  EXPECT_TRUE(c.added.empty());
  EXPECT_EQ(primitive_for_skill(d, *parse_term("grasp(broom)")), &take);
  EXPECT_FALSE(bind_primitive(take, *parse_term("take(a,b)")));
}

}  // namespace
}  // namespace situate

namespace situate {
namespace {

TEST(CommandRegistry, AProtocolForAnUndeclaredFailureKindIsRefused) {
  const Domain puddle = testing::shipped_domain("puddle");
  auto task = load_task_file(testing::source_path("inference/domains/puddle/task.json"));
  ASSERT_TRUE(task) << task.error().str();
  EXPECT_FALSE(check_task_against_domain(*task, puddle, "task.json"));  // door_locked is declared
  task->recovery.back().on = FailureKind("roof_caved_in");
  const auto e = check_task_against_domain(*task, puddle, "task.json");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->pointer, "/recovery/3/on");
  EXPECT_THAT(e->message, HasSubstr("roof_caved_in"));
}

}  // namespace
}  // namespace situate
