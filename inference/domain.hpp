#pragma once
// A domain: everything the daily-life inference cycle knows about one kind of place and task,
// read from a domain file (schemas/domain.schema.json). The engine is general; the paper's
// supermarket and the puddle at the door are two domains of it.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "inference/failure.hpp"
#include "inference/knowledge.hpp"
#include "inference/skill.hpp"
#include "inference/term.hpp"

namespace situate {

struct Location {
  std::string id;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // map frame, metres
};

struct Category {
  std::string id;
  std::string location;  // where items of this category belong
};

struct Item {
  std::string id;
  std::string category;
  std::map<std::string, double> attributes;  // e.g. grasp_success
};

// What the robot says for a term it says (say(T), an order's outcome): the specification
// module's templates (inference/phrasing.hpp). `text` names the pattern's variables in braces:
// i_will_bring_you(I) -> "I will bring you the {I}."
struct PhraseTemplate {
  Term pattern;
  std::string text;
};

struct RobotSpec {
  std::vector<std::string> arms;  // each free or holding one object
  std::string home;               // where the robot starts and serves customers
  // Where it hands things over to people (a customer, a patient): what it releases there
  // leaves the world it works in, and it never fetches from there.
  std::vector<std::string> handover;
};

// --- Diagnosis: rules A -> O and the weighted features that rank the hypotheses. ----------
// (The paper and the domain file call them heuristics; in the code "heuristic" is the
// planner's lower bound alone, inference/planning/heuristic.hpp.)
struct DiagnosisRule {
  Term action;                     // e.g. misplace(I)
  std::vector<Term> produces;      // e.g. on(I,N); N is the context variable when there are visits
  std::vector<Term> requires_;     // facts that must be known (e.g. belongs(I,N))
  std::vector<Term> unless;        // facts that rule the action out when known
  std::vector<Term> supported_by;  // known facts that make the action more plausible
  double prior = 0.0;              // plausibility of the action on its own
};

// One scoring feature: weight x feature. Features: count of actions matching any of `patterns`;
// L1 distance between the per-context count of produced facts matching `pattern` and the
// reported one; the sum of priors; the number of supporting facts known.
struct ScoringFeature {
  enum class Kind { kCount, kDistribution, kPrior, kSupport };
  std::string name;
  Kind kind = Kind::kCount;
  std::vector<Term> patterns;  // kCount: actions; kDistribution: one fact pattern
  double weight = 0.0;
};

struct DiagnosisSpec {
  std::string agent;                  // who acted unseen, e.g. "assistant"
  std::optional<Term> visit;          // e.g. move(N): the agent goes to context N
  std::vector<std::string> contexts;  // where the agent acts (shelves); empty: no visits
  std::optional<std::string> origin;  // where the agent comes from (for the route tie-break)
  std::optional<Term> observes;       // how a seen thing I at context N reads, e.g. on(I,N)
  std::vector<DiagnosisRule> rules;
  std::vector<ScoringFeature> scoring;  // the domain file's "heuristics"
  std::size_t max_tree_nodes = 200000;  // search budget for the full tree
};

// --- Decision making: premises -> goal actions with bonuses. ------------------------------
struct DecisionRule {
  std::string name;
  std::vector<Term> premises;  // over the diagnosis, the hypothesized world and what is known
  std::vector<Term> unless;
  Term goal;          // e.g. bring(I,N)
  std::string bonus;  // name in DecisionSpec::bonuses (beta, gamma)
};

struct DecisionSpec {
  std::map<std::string, double> bonuses;
  std::vector<DecisionRule> rules;
  bool one_action_per_object = true;
  // How a candidate is worth: its bonus (the paper), or its bonus less cost_weight x its
  // expected cost, the planner's admissible estimate for that goal action alone from where the
  // robot is (a goal action that does not pay now is left for a later cycle).
  enum class Weighing { kBonus, kBonusLessCost };
  Weighing weighing = Weighing::kBonus;
  double cost_weight = 1.0;  // bonus per unit of plan cost (time + risk), kBonusLessCost only
};

// --- Planning: primitive actions and how goal actions decompose into them. ----------------
// A number, or per-object values looked up in an item attribute / an explicit table.
struct ValueSpec {
  double constant = 0.0;
  std::string attribute;  // item attribute name, e.g. grasp_success
  std::string of;         // the parameter naming the item
  double fallback = 0.0;  // when the item lacks the attribute
};

struct PrimitiveSchema {
  std::string name;
  std::vector<std::string> params;            // e.g. [I, L]
  std::vector<std::string> label;             // params shown in the action string, e.g. [I]
  std::optional<std::string> moves_robot_to;  // a move: the parameter naming the destination
  std::optional<std::string> at;              // the robot must be at this (parameter or variable)
  std::vector<Term> pre;                      // facts that must hold (variables bind existentially)
  std::vector<Term> pre_not;                  // facts that must not hold
  std::vector<Term> add;
  std::vector<Term> del;                  // `_` deletes every match
  std::vector<std::string> not_after;     // primitive names that may not come right before
  std::optional<Term> immediately_after;  // e.g. search(I): must come right after it
  bool repeatable = false;                // may be used more than once (moves); used at least once
  ValueSpec success;                      // probability of success
  ValueSpec time;                         // time cost; a move adds travel time
  ValueSpec reward;
  // The robot skill that performs it, over the params: navigate(L), perceive(I), sweep(P).
  // Default: navigate(<moves_robot_to>) for a move, else a usual or declared skill of the
  // primitive's own name over its label parameters (parse_domain refuses any other).
  Term skill;
  // What the dialogue manager sees when it succeeds; absent: the skill's own event (a usual
  // skill's, inference/skill.hpp) or, for any other skill, done(<the primitive's label>).
  std::optional<Term> event;
  // What each kind of failure means, when it means more than failed(K): the event the dialogue
  // manager sees instead (a term over the parameters, e.g. not_found -> missing(I,L)).
  std::map<std::string, Term> failure_events;
};

// Facts perception can see (a puddle at the door): a pattern and the variable naming the place
// it is seen at; without one it is seen from anywhere.
struct Perceivable {
  Term pattern;
  std::optional<std::string> at;
};

struct GoalActionSchema {
  std::string name;
  std::vector<std::string> params;  // e.g. [I, From]
  std::string object;               // the parameter naming the object acted on
  std::vector<Term> where;          // binds helper variables, e.g. believed_at(I, From)
  std::vector<Term> steps;          // primitive actions, e.g. move(From), search(I)
};

struct PlanningSpec {
  std::vector<PrimitiveSchema> primitives;
  std::vector<GoalActionSchema> goal_actions;
  double risk_weight = 10.0;       // time units charged per nat of -ln(success)
  double time_per_distance = 1.0;  // travel time per metre
  // Carrying costs: each fact of this predicate (holding(A,I)) adds weight x time to a step,
  // for the busy arm and the chance of dropping what it holds.
  std::string carry_fact = "holding";
  double carry_weight = 0.0;
  std::size_t max_nodes = 2000000;
  // The memory a planning search may take (its nodes, open list, closed table and the
  // heuristic's caches): past it the search stops as at its node budget.
  std::size_t max_memory_mb = 1024;
};

struct Domain {
  std::string name;
  std::string description;
  std::vector<Location> locations;
  std::map<std::pair<std::string, std::string>, double> travel_costs;  // explicit, symmetric
  std::vector<Category> categories;
  std::vector<Item> items;
  // What a customer may ask for (orders, the kiosk): item ids; every item unless the domain
  // file lists them.
  std::vector<std::string> catalogue;
  RobotSpec robot;
  std::vector<Term> facts;  // further static facts of the domain
  // Skills beyond the usual ones that the domain's robot performs (generic skill commands).
  std::vector<SkillSpec> skills;
  // Failure kinds beyond the usual ones (inference/failure.hpp) that the domain's robot may
  // report and its tasks' recovery protocols may be chosen by: name and description.
  std::vector<std::pair<std::string, std::string>> failure_kinds;
  std::vector<Perceivable> perceivable;
  std::vector<PhraseTemplate> phrases;  // the domain file's "phrases"; none: the readable defaults
  DiagnosisSpec diagnosis;
  DecisionSpec decision;
  PlanningSpec planning;

  const Location* location(std::string_view id) const;
  // The item, or the product a unit of it names (soda.2: soda; inference/unit.hpp).
  const Item* item(std::string_view id) const;
  bool in_catalogue(std::string_view item) const;
  const Category* category(std::string_view id) const;
  bool is_handover(std::string_view location) const;
  const PrimitiveSchema* primitive(std::string_view name) const;
  const GoalActionSchema* goal_action(std::string_view name) const;
  const SkillSpec* skill(std::string_view name) const;
  // A usual failure kind, or one the domain declares.
  bool declares_failure(const FailureKind& k) const;
  // The item's home: the location of its category, or "" if it has none.
  std::string home_of(std::string_view item) const;
  // Travel cost between two locations: explicit if given, else Euclidean distance.
  double travel(std::string_view from, std::string_view to) const;
  // Static facts: location(L), item(I), category(I,C), belongs(I,L), arm(A), plus `facts`.
  FactBase static_facts() const;
  // Every predicate (name, arity) the domain speaks of: its facts, what perception sees, the
  // rules' and primitives' terms, and what the engine itself keeps (believed_at/2, holding/2,
  // free/1, robot_at/1, requested/1, on/2, ...). A fact of another predicate is one the domain
  // cannot express.
  std::set<std::pair<std::string, std::size_t>> predicates() const;
};

// A value of a primitive (success, time, reward) for the parameters bound in `b`: the constant,
// or the item attribute of the parameter it names (its fallback when the item lacks it).
double value_of(const Domain& domain, const ValueSpec& v, const Bindings& b);

}  // namespace situate
