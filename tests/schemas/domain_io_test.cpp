// Domain files: the shipped supermarket loads, and every kind of bad input comes back as an
// Error naming the file and the exact JSON pointer of the fault. Bad inputs are mostly the
// shipped file with one thing broken, so each test shows the one fault it is about.
#include "schemas/domain_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "schemas/json_io.hpp"

namespace situate {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string kSupermarket =
    std::string(SITUATE_SOURCE_DIR) + "/inference/domains/supermarket/domain.json";
const std::string kData = std::string(SITUATE_SOURCE_DIR) + "/tests/schemas/data/";

json supermarket() {
  auto j = read_json_file(kSupermarket);
  if (!j) ADD_FAILURE() << j.error().str();
  return j ? *j : json::object();
}

std::string temp_file(const std::string& name, const std::string& content) {
  // The pid keeps two runs of the suite (two build trees) from sharing files.
  std::string path =
      ::testing::TempDir() + "situate_domain_io_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

// Parses `j` as "domain.json" and checks the fault's place and wording.
void expect_fault(const json& j, const std::string& pointer, const std::string& words) {
  const auto d = parse_domain(j, "domain.json");
  ASSERT_FALSE(d.ok()) << "expected a fault at " << pointer;
  EXPECT_EQ(d.error().source, "domain.json");
  EXPECT_EQ(d.error().pointer, pointer) << d.error().str();
  EXPECT_THAT(d.error().message, HasSubstr(words)) << d.error().str();
  EXPECT_EQ(d.error().str().find('\n'), std::string::npos) << "one line: " << d.error().str();
}

// --- The shipped file -----------------------------------------------------------------------

TEST(DomainIo, ShippedSupermarketLoads) {
  const auto d = load_domain_file(kSupermarket);
  ASSERT_TRUE(d.ok()) << d.error().str();
  EXPECT_EQ(d->name, "supermarket");
  ASSERT_EQ(d->locations.size(), 5u);
  EXPECT_EQ(d->locations[3].id, "shelf3");
  EXPECT_DOUBLE_EQ(d->locations[3].position.x(), 3.0);
  ASSERT_EQ(d->categories.size(), 3u);
  EXPECT_EQ(d->categories[1].location, "shelf2");
  ASSERT_EQ(d->items.size(), 5u);
  EXPECT_EQ(d->items[4].id, "biscuits");
  EXPECT_DOUBLE_EQ(d->items[1].attributes.at("grasp_success"), 0.20);
  EXPECT_EQ(d->robot.arms, (std::vector<std::string>{"right", "left"}));
  EXPECT_EQ(d->robot.home, "customer");
  EXPECT_TRUE(d->travel_costs.empty());

  const auto& diag = d->diagnosis;
  EXPECT_EQ(diag.agent, "assistant");
  ASSERT_TRUE(diag.visit.has_value());
  EXPECT_EQ(diag.visit->str(), "move(N)");
  EXPECT_EQ(diag.contexts, (std::vector<std::string>{"shelf1", "shelf2", "shelf3"}));
  EXPECT_EQ(diag.origin, "warehouse");
  EXPECT_EQ(diag.observes->str(), "on(I,N)");
  ASSERT_EQ(diag.rules.size(), 2u);
  EXPECT_EQ(diag.rules[1].action.str(), "misplace(I)");
  EXPECT_EQ(diag.rules[1].unless.at(0).str(), "belongs(I,N)");
  EXPECT_EQ(diag.rules[0].requires_.at(0).str(), "belongs(I,N)");
  ASSERT_EQ(diag.scoring.size(), 3u);
  EXPECT_EQ(diag.scoring[1].kind, ScoringFeature::Kind::kDistribution);
  EXPECT_EQ(diag.scoring[1].patterns.at(0).str(), "on(_,N)");
  EXPECT_EQ(diag.scoring[2].kind, ScoringFeature::Kind::kCount);
  EXPECT_EQ(diag.scoring[2].patterns.size(), 2u);
  EXPECT_DOUBLE_EQ(diag.scoring[2].weight, 3.0);
  EXPECT_EQ(diag.max_tree_nodes, 200000u);

  const auto& dec = d->decision;
  EXPECT_DOUBLE_EQ(dec.bonuses.at("beta"), 10.0);
  EXPECT_TRUE(dec.one_action_per_object);
  ASSERT_EQ(dec.rules.size(), 3u);
  EXPECT_EQ(dec.rules[2].goal.str(), "rearrange(I,H)");
  EXPECT_EQ(dec.rules[2].bonus, "gamma");
  EXPECT_EQ(dec.rules[2].unless.at(0).str(), "believed_at(I,H)");
  EXPECT_EQ(dec.rules[0].premises.size(), 3u);

  const auto& plan = d->planning;
  EXPECT_DOUBLE_EQ(plan.risk_weight, 10.0);
  ASSERT_EQ(plan.primitives.size(), 4u);
  const auto& move = plan.primitives[0];
  EXPECT_EQ(move.label, (std::vector<std::string>{"L"}));  // label defaults to params
  EXPECT_EQ(move.moves_robot_to, "L");
  EXPECT_TRUE(move.repeatable);
  EXPECT_EQ(move.not_after, (std::vector<std::string>{"move"}));
  EXPECT_DOUBLE_EQ(move.success.constant, 0.95);
  const auto& grasp = plan.primitives[2];
  EXPECT_EQ(grasp.immediately_after->str(), "search(I)");
  EXPECT_EQ(grasp.success.attribute, "grasp_success");
  EXPECT_EQ(grasp.success.of, "I");
  EXPECT_DOUBLE_EQ(grasp.success.fallback, 0.8);
  EXPECT_DOUBLE_EQ(grasp.time.constant, 5.0);
  EXPECT_EQ(grasp.del.at(2).str(), "believed_at(I,_)");
  EXPECT_FALSE(grasp.repeatable);
  EXPECT_EQ(plan.primitives[3].label, (std::vector<std::string>{"I"}));
  EXPECT_EQ(plan.primitives[1].at, "L");
  ASSERT_EQ(plan.goal_actions.size(), 2u);
  EXPECT_EQ(plan.goal_actions[1].object, "I");
  EXPECT_EQ(plan.goal_actions[1].where.at(0).str(), "believed_at(I,From)");
  EXPECT_EQ(plan.goal_actions[0].steps.at(4).str(), "release(I,customer)");
}

TEST(DomainIo, OptionalPartsAreRead) {
  json j = supermarket();
  j["travel_costs"] = json::array({{{"from", "shelf1"}, {"to", "warehouse"}, {"cost", 7.5}}});
  j["facts"] = json::array({"fragile(beer)"});
  j["diagnosis"]["max_tree_nodes"] = 1000;
  j["diagnosis"]["rules"][0]["prior"] = 0.7;
  j["diagnosis"]["heuristics"].push_back({{"name", "plausible"}, {"weight", 2}, {"prior", true}});
  j["decision"]["one_action_per_object"] = false;
  j["planning"]["max_nodes"] = 50;
  j["planning"]["max_memory_mb"] = 64;
  const auto d = parse_domain(j, "domain.json");
  ASSERT_TRUE(d.ok()) << d.error().str();
  // A travel cost holds both ways.
  EXPECT_DOUBLE_EQ(d->travel_costs.at({"shelf1", "warehouse"}), 7.5);
  EXPECT_DOUBLE_EQ(d->travel_costs.at({"warehouse", "shelf1"}), 7.5);
  EXPECT_EQ(d->facts.at(0).str(), "fragile(beer)");
  EXPECT_EQ(d->diagnosis.max_tree_nodes, 1000u);
  EXPECT_DOUBLE_EQ(d->diagnosis.rules[0].prior, 0.7);
  EXPECT_EQ(d->diagnosis.scoring.back().kind, ScoringFeature::Kind::kPrior);
  EXPECT_FALSE(d->decision.one_action_per_object);
  EXPECT_EQ(d->planning.max_nodes, 50u);
  EXPECT_EQ(d->planning.max_memory_mb, 64u);
  EXPECT_EQ(parse_domain(supermarket(), "domain.json")->planning.max_memory_mb, 1024u);
}

TEST(DomainIo, PlanningMemoryLimitMustBePositive) {
  json j = supermarket();
  j["planning"]["max_memory_mb"] = 0;
  expect_fault(j, "/planning/max_memory_mb", "must be at least 1, found 0");
}

// --- Schema faults ------------------------------------------------------------------------

TEST(DomainIo, MissingFieldPointsAtItsObject) {
  json j = supermarket();
  j["items"][2].erase("category");
  expect_fault(j, "/items/2", "missing required property 'category'");
}

TEST(DomainIo, MissingTopLevelSectionPointsAtTheRoot) {
  json j = supermarket();
  j.erase("planning");
  expect_fault(j, "", "missing required property 'planning'");
}

TEST(DomainIo, WrongTypeNamesExpectedAndFound) {
  json j = supermarket();
  j["items"][3]["category"] = 42;
  expect_fault(j, "/items/3/category", "expected a string, found 42");
}

TEST(DomainIo, WrongTypeOfAValueSpec) {
  json j = supermarket();
  j["planning"]["primitives"][2]["success"] = "high";
  expect_fault(j, "/planning/primitives/2/success",
               "expected a number or an object, found a string");
}

TEST(DomainIo, ValueSpecObjectNeedsAllItsFields) {
  json j = supermarket();
  j["planning"]["primitives"][2]["success"].erase("of");
  expect_fault(j, "/planning/primitives/2/success", "missing required property 'of'");
}

TEST(DomainIo, UnknownPropertyPointsAtIt) {
  json j = supermarket();
  j["locations"][0]["colour"] = "red";
  expect_fault(j, "/locations/0/colour", "unknown property 'colour' (allowed: id, position)");
}

TEST(DomainIo, ProbabilityAboveOne) {
  json j = supermarket();
  j["planning"]["primitives"][0]["success"] = 1.5;
  expect_fault(j, "/planning/primitives/0/success", "must be at most 1, found 1.5");
}

TEST(DomainIo, NegativeTravelCost) {
  json j = supermarket();
  j["travel_costs"] = json::array({{{"from", "shelf1"}, {"to", "shelf2"}, {"cost", -1}}});
  expect_fault(j, "/travel_costs/0/cost", "must be at least 0, found -1");
}

TEST(DomainIo, NoLocations) {
  json j = supermarket();
  j["locations"] = json::array();
  expect_fault(j, "/locations", "needs at least 1 entry");
}

TEST(DomainIo, IdThatReadsAsAVariable) {
  json j = supermarket();
  j["locations"][1]["id"] = "Shelf1";
  expect_fault(j, "/locations/1/id", "'Shelf1' is not allowed here");
}

TEST(DomainIo, HeuristicNeedsExactlyOneFeature) {
  json j = supermarket();
  j["diagnosis"]["heuristics"][0]["prior"] = true;
  expect_fault(j, "/diagnosis/heuristics/0",
               "needs exactly one of count, distribution, prior, support (found count, prior)");
  j["diagnosis"]["heuristics"][0].erase("count");
  j["diagnosis"]["heuristics"][0].erase("prior");
  expect_fault(j, "/diagnosis/heuristics/0", "(found none)");
}

// --- Terms --------------------------------------------------------------------------------

TEST(DomainIo, UnparsableTermPointsAtTheString) {
  json j = supermarket();
  j["diagnosis"]["rules"][0]["produces"][0] = "on(I,N";
  expect_fault(j, "/diagnosis/rules/0/produces/0", "cannot read the term: ',' or ')' was expected");
}

TEST(DomainIo, UnparsableTermInAStep) {
  json j = supermarket();
  j["planning"]["goal_actions"][1]["steps"][3] = "move(To))";
  expect_fault(j, "/planning/goal_actions/1/steps/3", "unexpected ')' after the term");
}

TEST(DomainIo, FactMustBeGround) {
  json j = supermarket();
  j["facts"] = json::array({"fragile(beer)", "likes(X,soda)"});
  expect_fault(j, "/facts/1", "must be ground");
}

TEST(DomainIo, BareVariableIsNotAnAction) {
  json j = supermarket();
  j["diagnosis"]["rules"][1]["action"] = "A";
  expect_fault(j, "/diagnosis/rules/1/action", "bare variable 'A'");
}

TEST(DomainIo, PhrasesAreReadWithTheirPatterns) {
  const auto d = parse_domain(supermarket(), "domain.json");
  ASSERT_TRUE(d.ok()) << d.error().str();
  const auto p = std::find_if(d->phrases.begin(), d->phrases.end(), [](const PhraseTemplate& ph) {
    return ph.pattern.str() == "i_will_bring_you(I)";
  });
  ASSERT_NE(p, d->phrases.end());
  EXPECT_EQ(p->text, "I will bring you the {I}.");
}

TEST(DomainIo, APhraseNamingAVariableItsTermLacks) {
  json j = supermarket();
  j["phrases"]["i_will_bring_you(I)"] = "I will bring you the {Item}.";
  expect_fault(j, "/phrases/i_will_bring_you(I)", "'{Item}' names no variable");
  j = supermarket();
  j["phrases"]["noted(I,L)"] = "Noted {I} at {L";
  expect_fault(j, "/phrases/noted(I,L)", "never closed");
}

TEST(DomainIo, APhraseForATermThatDoesNotParse) {
  json j = supermarket();
  j["phrases"]["i_will_bring_you(I"] = "I will bring it.";
  expect_fault(j, "/phrases/i_will_bring_you(I", "");
  j = supermarket();
  j["phrases"]["Anything"] = "Hm.";
  expect_fault(j, "/phrases/Anything", "bare variable");
  j = supermarket();
  j["phrases"]["goodbye"] = 3;
  expect_fault(j, "/phrases/goodbye", "");
}

// --- Unique ids ---------------------------------------------------------------------------

TEST(DomainIo, DuplicateLocation) {
  json j = supermarket();
  j["locations"][3]["id"] = "shelf1";
  expect_fault(j, "/locations/3/id", "duplicate location 'shelf1' (first at /locations/1)");
}

TEST(DomainIo, DuplicateCategoryItemPrimitiveGoalAction) {
  json j = supermarket();
  j["categories"][2]["id"] = "food";
  expect_fault(j, "/categories/2/id", "duplicate category 'food'");
  j = supermarket();
  j["items"][4]["id"] = "soda";
  expect_fault(j, "/items/4/id", "duplicate item 'soda'");
  j = supermarket();
  j["planning"]["primitives"][3]["name"] = "grasp";
  expect_fault(j, "/planning/primitives/3/name", "duplicate primitive 'grasp'");
  j = supermarket();
  j["planning"]["goal_actions"][1]["name"] = "bring";
  expect_fault(j, "/planning/goal_actions/1/name", "duplicate goal action 'bring'");
}

// --- References ---------------------------------------------------------------------------

TEST(DomainIo, UnknownCategoryOfAnItem) {
  json j = supermarket();
  j["items"][1]["category"] = "toys";
  expect_fault(j, "/items/1/category", "unknown category 'toys' (known: bread, drinks, food)");
}

TEST(DomainIo, UnknownLocationReferences) {
  json j = supermarket();
  j["categories"][0]["location"] = "shelf9";
  expect_fault(j, "/categories/0/location", "unknown location 'shelf9'");
  j = supermarket();
  j["robot"]["home"] = "kitchen";
  expect_fault(j, "/robot/home", "unknown location 'kitchen'");
  j = supermarket();
  j["robot"]["handover"] = json::array({"customer", "till"});
  expect_fault(j, "/robot/handover/1", "unknown location 'till'");
  j = supermarket();
  j["robot"]["handover"] = json::array({"customer", "customer"});
  expect_fault(j, "/robot/handover/1", "'customer' is listed twice");
  j = supermarket();
  j["diagnosis"]["contexts"][1] = "shelf7";
  expect_fault(j, "/diagnosis/contexts/1", "unknown location 'shelf7'");
  j = supermarket();
  j["diagnosis"]["origin"] = "backroom";
  expect_fault(j, "/diagnosis/origin", "unknown location 'backroom'");
  j = supermarket();
  j["travel_costs"] = json::array({{{"from", "shelf1"}, {"to", "roof"}, {"cost", 1}}});
  expect_fault(j, "/travel_costs/0/to", "unknown location 'roof'");
}

TEST(DomainIo, TravelCostGivenTwice) {
  json j = supermarket();
  j["travel_costs"] = json::array({{{"from", "shelf1"}, {"to", "shelf2"}, {"cost", 1}},
                                   {{"from", "shelf2"}, {"to", "shelf1"}, {"cost", 2}}});
  expect_fault(j, "/travel_costs/1", "already given at /travel_costs/0");
}

TEST(DomainIo, UnknownBonus) {
  json j = supermarket();
  j["decision"]["rules"][2]["bonus"] = "delta";
  expect_fault(j, "/decision/rules/2/bonus", "unknown bonus 'delta' (known: beta, gamma)");
}

TEST(DomainIo, TheDecisionWeighsBonusesUnlessToldToWeighCosts) {
  const auto paper = parse_domain(supermarket(), "domain.json");
  ASSERT_TRUE(paper.ok()) << paper.error().str();
  EXPECT_EQ(paper->decision.weighing, DecisionSpec::Weighing::kBonus);
  json j = supermarket();
  j["decision"]["weigh"] = "bonus_less_cost";
  j["decision"]["cost_weight"] = 0.25;
  const auto d = parse_domain(j, "domain.json");
  ASSERT_TRUE(d.ok()) << d.error().str();
  EXPECT_EQ(d->decision.weighing, DecisionSpec::Weighing::kBonusLessCost);
  EXPECT_DOUBLE_EQ(d->decision.cost_weight, 0.25);
}

TEST(DomainIo, AnUnknownWeighingOrAWeightWithoutIt) {
  json j = supermarket();
  j["decision"]["weigh"] = "cheapest";
  expect_fault(j, "/decision/weigh", "cheapest");
  j = supermarket();
  j["decision"]["cost_weight"] = 1.0;
  expect_fault(j, "/decision/cost_weight", "needs \"weigh\": \"bonus_less_cost\"");
  j = supermarket();
  j["decision"]["weigh"] = "bonus_less_cost";
  j["decision"]["cost_weight"] = -1.0;
  expect_fault(j, "/decision/cost_weight", "");
}

TEST(DomainIo, DecisionGoalMustBeAGoalAction) {
  json j = supermarket();
  j["decision"]["rules"][0]["then"] = "fetch(I,N)";
  expect_fault(j, "/decision/rules/0/then", "unknown goal action 'fetch'");
  j["decision"]["rules"][0]["then"] = "bring(I)";
  expect_fault(j, "/decision/rules/0/then", "takes 2 arguments, 'bring(I)' gives 1");
}

TEST(DomainIo, UnknownPrimitiveInAStep) {
  json j = supermarket();
  j["planning"]["goal_actions"][0]["steps"][2] = "grab(I)";
  expect_fault(j, "/planning/goal_actions/0/steps/2", "unknown primitive 'grab'");
}

TEST(DomainIo, StepWithTheWrongArity) {
  json j = supermarket();
  j["planning"]["goal_actions"][0]["steps"][4] = "release(I)";
  expect_fault(j, "/planning/goal_actions/0/steps/4", "primitive 'release' takes 2 arguments");
}

TEST(DomainIo, GoalObjectMustBeAParameter) {
  json j = supermarket();
  j["planning"]["goal_actions"][0]["object"] = "Thing";
  expect_fault(j, "/planning/goal_actions/0/object",
               "'Thing' is not a parameter of goal action 'bring'");
}

TEST(DomainIo, UnknownPrimitiveInNotAfterAndImmediatelyAfter) {
  json j = supermarket();
  j["planning"]["primitives"][0]["not_after"] = json::array({"move", "jump"});
  expect_fault(j, "/planning/primitives/0/not_after/1", "unknown primitive 'jump'");
  j = supermarket();
  j["planning"]["primitives"][2]["immediately_after"] = "look(I)";
  expect_fault(j, "/planning/primitives/2/immediately_after", "unknown primitive 'look'");
}

TEST(DomainIo, LabelAndDestinationMustBeParameters) {
  json j = supermarket();
  j["planning"]["primitives"][3]["label"] = json::array({"X"});
  expect_fault(j, "/planning/primitives/3/label/0",
               "'X' is not a parameter of primitive 'release'");
  j = supermarket();
  j["planning"]["primitives"][0]["moves_robot_to"] = "To";
  expect_fault(j, "/planning/primitives/0/moves_robot_to", "'To' is not a parameter");
}

TEST(DomainIo, ValueSpecOfMustBeAParameter) {
  json j = supermarket();
  j["planning"]["primitives"][2]["success"]["of"] = "J";
  expect_fault(j, "/planning/primitives/2/success/of",
               "'J' is not a parameter of primitive 'grasp'");
}

TEST(DomainIo, ItemAttributeUsedAsSuccessMustBeAProbability) {
  json j = supermarket();
  j["items"][0]["attributes"]["grasp_success"] = 1.7;
  expect_fault(j, "/items/0/attributes/grasp_success", "must be between 0 and 1, found 1.7");
}

// --- Variables ----------------------------------------------------------------------------

TEST(DomainIo, UnboundVariableInADecisionRule) {
  json j = supermarket();
  j["decision"]["rules"][0]["then"] = "bring(I,M)";
  expect_fault(j, "/decision/rules/0/then", "variable 'M' of 'bring(I,M)' is not bound");
}

TEST(DomainIo, UnboundVariableInAStep) {
  json j = supermarket();
  j["planning"]["goal_actions"][0]["steps"][3] = "move(Somewhere)";
  expect_fault(j, "/planning/goal_actions/0/steps/3", "variable 'Somewhere'");
  // `where` binds helper variables: removing it unbinds From in rearrange.
  j = supermarket();
  j["planning"]["goal_actions"][1].erase("where");
  expect_fault(j, "/planning/goal_actions/1/steps/0", "variable 'From'");
}

TEST(DomainIo, UnboundVariableInAnEffect) {
  json j = supermarket();
  j["planning"]["primitives"][3]["add"][0] = "free(B)";
  expect_fault(j, "/planning/primitives/3/add/0", "variable 'B' of 'free(B)'");
}

TEST(DomainIo, RobotMustBeAtAParameterOrAKnownLocation) {
  json j = supermarket();
  j["planning"]["primitives"][1]["at"] = "M";
  expect_fault(j, "/planning/primitives/1/at", "'M' is neither a parameter");
  j["planning"]["primitives"][1]["at"] = "attic";
  expect_fault(j, "/planning/primitives/1/at", "unknown location 'attic'");
}

// --- immediately_after cycles -------------------------------------------------------------

TEST(DomainIo, TwoPrimitivesEachRightAfterTheOther) {
  json j = supermarket();
  j["planning"]["primitives"][1]["immediately_after"] = "grasp(I)";  // search after grasp
  expect_fault(j, "/planning/primitives/1/immediately_after", "cycle (search -> grasp -> search)");
}

TEST(DomainIo, PrimitiveRightAfterItself) {
  json j = supermarket();
  j["planning"]["primitives"][2]["immediately_after"] = "grasp(I)";
  expect_fault(j, "/planning/primitives/2/immediately_after", "cycle (grasp -> grasp)");
}

TEST(DomainIo, LongerImmediatelyAfterCycle) {
  json j = supermarket();
  // release right after grasp, search right after release; grasp already follows search.
  j["planning"]["primitives"][3]["immediately_after"] = "grasp(I)";
  j["planning"]["primitives"][1]["immediately_after"] = "release(I,_)";
  expect_fault(j, "/planning/primitives/1/immediately_after",
               "cycle (search -> release -> grasp -> search)");
}

TEST(DomainIo, ChainWithoutACycleIsFine) {
  json j = supermarket();
  j["planning"]["primitives"][3]["immediately_after"] = "grasp(I)";
  const auto d = parse_domain(j, "domain.json");
  EXPECT_TRUE(d.ok()) << d.error().str();
}

// --- Concurrency --------------------------------------------------------------------------

TEST(DomainIo, ValidatesFromManyThreadsAtOnce) {
  // The compiled schema is shared; the first calls race to build it.
  const json j = supermarket();
  std::atomic<int> loaded{0};
  std::vector<std::thread> threads;
  threads.reserve(8);
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int k = 0; k < 5; ++k)
        if (parse_domain(j, "domain.json").ok()) ++loaded;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(loaded.load(), 40);
}

// --- Files --------------------------------------------------------------------------------

TEST(DomainIo, NonexistentFile) {
  const std::string path = ::testing::TempDir() + "situate_no_such_domain.json";
  const auto d = load_domain_file(path);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().source, path);
  EXPECT_EQ(d.error().pointer, "");
  EXPECT_THAT(d.error().message, HasSubstr("cannot open the file"));
}

TEST(DomainIo, DirectoryIsNotAFile) {
  const auto d = load_domain_file(kData);
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.error().message, HasSubstr("is a directory"));
}

TEST(DomainIo, EmptyFile) {
  const std::string path = kData + "empty.json";
  const auto d = load_domain_file(path);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().source, path);
  EXPECT_EQ(d.error().pointer, "");
  EXPECT_THAT(d.error().message, HasSubstr("empty"));
  const auto blank = load_domain_file(temp_file("blank.json", "  \n\t\n"));
  ASSERT_FALSE(blank.ok());
  EXPECT_THAT(blank.error().message, HasSubstr("empty"));
}

TEST(DomainIo, MalformedJsonNamesLineAndColumn) {
  // data/malformed.domain.json: line 7 is `    { "id": "shelf2" "position": [2.0, 0.0] },`,
  // a missing comma before "position"; nlohmann stops at the end of that token (column 31).
  const std::string path = kData + "malformed.domain.json";
  const auto d = load_domain_file(path);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().source, path);
  EXPECT_EQ(d.error().pointer, "");
  EXPECT_THAT(d.error().message, HasSubstr("malformed JSON at line 7, column 31: "));
  EXPECT_THAT(d.error().message, HasSubstr("syntax error"));
}

TEST(DomainIo, MalformedJsonColumnCountsCharacters) {
  // Two-byte characters before the fault count once each, as an editor shows them: the ']'
  // is character 19 of line 2 (byte 21).
  const auto path = temp_file("utf8.json", "{\n  \"name\": \"caf\xc3\xa9\xc3\xa9\" ]\n}");
  const auto j = read_json_file(path);
  ASSERT_FALSE(j.ok());
  EXPECT_THAT(j.error().message, HasSubstr("at line 2, column 19:"));
}

// Found by the fuzzers (tests/fuzz/corpus/*/regression-number-overflow): a number too large
// for a double is an error value, not an exception out of the parser.
TEST(DomainIo, ANumberTooLargeIsAnErrorNotACrash) {
  const auto j = parse_json_text("10e999", "x.json");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.error().source, "x.json");
  EXPECT_THAT(j.error().message, HasSubstr("number overflow"));
  const auto d = load_domain_file(temp_file(
      "overflow.json", R"({"name": "x", "locations": [{"id": "a", "position": [1e999, 0]}]})"));
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.error().message, HasSubstr("number overflow"));
}

// A key given twice in one object is refused with the pointer of the second: nlohmann would
// keep the last value without a word ({"item":"soda","item":"beer"} ordering a beer).
TEST(DomainIo, AKeyGivenTwiceIsRefusedWithItsPointer) {
  const auto j = parse_json_text(R"({"item": "soda", "item": "beer"})", "body");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.error().pointer, "/item");
  EXPECT_THAT(j.error().message, HasSubstr("'item' is given twice"));
  const auto nested =
      parse_json_text(R"({"a": [{"x": 1}, [2, 3], {"y": {"z": 0}, "x": 1, "x": 2}]})", "body");
  ASSERT_FALSE(nested.ok());
  EXPECT_EQ(nested.error().pointer, "/a/2/x");
  const auto domain = load_domain_file(temp_file("twice.json", R"({"name": "x", "name": "y"})"));
  ASSERT_FALSE(domain.ok());
  EXPECT_EQ(domain.error().pointer, "/name");
  // The same key in different objects is no duplicate.
  EXPECT_TRUE(
      parse_json_text(R"({"a": {"x": 1}, "b": {"x": 1}, "c": [{"x": 1}, {"x": 2}]})", "body").ok());
  EXPECT_TRUE(parse_json_text(R"([{"k": 1}, {"k": 1}])", "body").ok());
}

TEST(DomainIo, MalformedJsonAtTheEnd) {
  const auto path = temp_file("truncated.json", "{\n  \"name\": [1, 2");
  const auto j = read_json_file(path);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.error().source, path);
  EXPECT_THAT(j.error().message, HasSubstr("malformed JSON at line 2"));
}

TEST(DomainIo, HugeFileIsRefusedWithItsSize) {
  const std::size_t size = kDefaultMaxJsonBytes + 10;
  const auto path = temp_file("huge.json", "[" + std::string(size - 2, ' ') + "]");
  const auto d = load_domain_file(path);
  std::filesystem::remove(path);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().source, path);
  EXPECT_EQ(d.error().pointer, "");
  EXPECT_THAT(d.error().message, HasSubstr("too large: " + std::to_string(size) + " bytes"));
  EXPECT_THAT(d.error().message, HasSubstr("the limit is " + std::to_string(kDefaultMaxJsonBytes)));
}

TEST(DomainIo, SmallerLimit) {
  const auto path = temp_file("small.json", "[1, 2, 3, 4, 5, 6, 7, 8, 9]");
  EXPECT_TRUE(read_json_file(path, 27).ok());
  const auto j = read_json_file(path, 26);
  ASSERT_FALSE(j.ok());
  EXPECT_THAT(j.error().message, HasSubstr("too large: 27 bytes"));
}

TEST(DomainIo, DeepNestingIsRefusedBeforeParsing) {
  const auto path = temp_file("deep.json", std::string(10000, '[') + std::string(10000, ']'));
  const auto j = read_json_file(path);
  ASSERT_FALSE(j.ok());
  EXPECT_THAT(j.error().message,
              HasSubstr("nested more than 128 levels deep at line 1, column 129"));
}

TEST(DomainIo, NotAnObjectAtAll) {
  const auto path = temp_file("array.json", "[1, 2]");
  const auto d = load_domain_file(path);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().source, path);
  EXPECT_EQ(d.error().pointer, "");
  EXPECT_THAT(d.error().message, HasSubstr("expected an object, found an array"));
}

TEST(DomainIo, FixtureWithAWrongReference) {
  // data/unknown-primitive.domain.json: the shipped file with "grab(I)" as a step of bring.
  const std::string path = kData + "unknown-primitive.domain.json";
  const auto d = load_domain_file(path);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().source, path);
  EXPECT_EQ(d.error().pointer, "/planning/goal_actions/0/steps/2");
  EXPECT_EQ(d.error().str(), path +
                                 ": at /planning/goal_actions/0/steps/2: unknown primitive 'grab' "
                                 "(known: grasp, move, release, search)");
}

TEST(DomainIo, PointerTokensAreEscaped) {
  json j = supermarket();
  j["items"][0]["attributes"]["a/b~c"] = "heavy";
  expect_fault(j, "/items/0/attributes/a~1b~0c", "expected a number, found a string");
  EXPECT_EQ(pointer_join("/x", "a/b~c"), "/x/a~1b~0c");
}

}  // namespace
}  // namespace situate

namespace situate {
namespace {

// --- Skills, the catalogue and what perception sees ------------------------------------------

TEST(DomainIo, PrimitivesNameTheirSkills) {
  const auto d = load_domain_file(kSupermarket);
  ASSERT_TRUE(d.ok()) << d.error().str();
  EXPECT_EQ(d->primitive("move")->skill.str(), "navigate(L)");
  EXPECT_EQ(d->primitive("search")->skill.str(), "perceive(I)");
  EXPECT_EQ(d->catalogue, (std::vector<std::string>{"soda", "beer", "soup", "cereal", "biscuits"}));
  const auto puddle =
      load_domain_file(std::string(SITUATE_SOURCE_DIR) + "/inference/domains/puddle/domain.json");
  ASSERT_TRUE(puddle.ok()) << puddle.error().str();
  EXPECT_EQ(puddle->primitive("sweep")->skill.str(), "sweep(P)");  // the default: its own name
  EXPECT_EQ(puddle->primitive("take")->skill.str(), "grasp(X)");
  EXPECT_TRUE(puddle->skill("sweep"));
  EXPECT_TRUE(puddle->catalogue.empty());
}

TEST(DomainIo, AnUndeclaredSkillIsRefused) {
  json j = supermarket();
  j["planning"]["primitives"][2]["skill"] = "pinch(I)";
  expect_fault(j, "/planning/primitives/2/skill", "do not declare 'pinch'");
  j["skills"] = json::array({{{"name", "pinch"}, {"params", {"item"}}}});
  EXPECT_TRUE(parse_domain(j, "domain.json").ok());
}

// A primitive without a skill key is performed by a skill of its own name over its label,
// which must be a usual skill or a declared one: the supermarket without its skill keys would
// otherwise run `search` as a generic skill no robot has, and never perceive.
TEST(DomainIo, ADefaultSkillTheRobotCannotPerformIsRefused) {
  json j = supermarket();
  for (auto& prim : j["planning"]["primitives"]) prim.erase("skill");
  expect_fault(j, "/planning/primitives/1/skill",
               "primitive 'search' names no skill, and its default 'search(I)'");
  expect_fault(j, "/planning/primitives/1/skill", "do not declare 'search'");
  // The other three defaults are usual skills: navigate(L) for a move, grasp(I), release(I).
  j["planning"]["primitives"][1]["skill"] = "perceive(I)";
  const auto d = parse_domain(j, "domain.json");
  ASSERT_TRUE(d.ok()) << d.error().str();
  EXPECT_EQ(d->primitive("move")->skill.str(), "navigate(L)");
  EXPECT_EQ(d->primitive("grasp")->skill.str(), "grasp(I)");
  EXPECT_EQ(d->primitive("release")->skill.str(), "release(I)");
  EXPECT_TRUE(d->skills.empty());  // nothing declared behind the domain's back
  // A default the domain declares is a generic skill command, as the puddle's sweep.
  j["planning"]["primitives"][1].erase("skill");
  j["skills"] = json::array({{{"name", "search"}, {"params", {"item"}}}});
  const auto declared = parse_domain(j, "domain.json");
  ASSERT_TRUE(declared.ok()) << declared.error().str();
  EXPECT_EQ(declared->primitive("search")->skill.str(), "search(I)");
}

TEST(DomainIo, AMisspeltSkillIsRefused) {
  json j = supermarket();
  j["planning"]["primitives"][0]["skill"] = "navigat(L)";
  expect_fault(j, "/planning/primitives/0/skill",
               "'navigat(L)' is not a usual robot skill (navigate/1, perceive/0-1, grasp/1, "
               "release/1, say/1) and the domain's skills do not declare 'navigat'");
  j["planning"]["primitives"][0]["skill"] = "navigate(L,L)";  // the usual name, another arity
  expect_fault(j, "/planning/primitives/0/skill", "do not declare 'navigate'");
}

TEST(DomainIo, ASkillWithAnUnboundVariableIsRefused) {
  json j = supermarket();
  j["planning"]["primitives"][2]["skill"] = "grasp(Z)";
  expect_fault(j, "/planning/primitives/2/skill", "variable 'Z'");
}

TEST(DomainIo, AUsualSkillNeedsNoDeclaration) {
  json j = supermarket();
  j["skills"] = json::array({{{"name", "grasp"}}});
  expect_fault(j, "/skills/0/name", "usual skill");
}

TEST(DomainIo, TheCatalogueNamesItems) {
  json j = supermarket();
  j["catalogue"] = json::array({"soda", "caviar"});
  expect_fault(j, "/catalogue/1", "caviar");
  j["catalogue"] = json::array({"soda", "soda"});
  expect_fault(j, "/catalogue", "uniqueness");  // the schema says so first
}

TEST(DomainIo, PerceivableFactsNameTheirPlaceVariable) {
  json j = supermarket();
  j["perceivable"] = json::array({{{"fact", "spill(P)"}, {"at", "Q"}}});
  expect_fault(j, "/perceivable/0/at", "'Q' is not a variable");
}

}  // namespace
}  // namespace situate

namespace situate {
namespace {

TEST(DomainIo, FailureKindsAreDeclaredOnce) {
  json j = supermarket();
  j["failure_kinds"] = json::array({{{"name", "shelf_empty"}}});
  auto d = parse_domain(j, "domain.json");
  ASSERT_TRUE(d.ok()) << d.error().str();
  EXPECT_TRUE(d->declares_failure(FailureKind("shelf_empty")));
  EXPECT_TRUE(d->declares_failure(FailureKind::kNotFound));
  EXPECT_FALSE(d->declares_failure(FailureKind("jammed")));
  j["failure_kinds"] = json::array({{{"name", "not_found"}}});
  expect_fault(j, "/failure_kinds/0/name", "usual failure kind");
}

}  // namespace
}  // namespace situate
