#pragma once
// A simulated robot in a simulated world, behind the RobotPort: the world's truth (truth.hpp:
// the true contents of every location, from a world file; the true facts; each robot's body,
// its position and arms), which several robots may share, and the outcomes of moves and grasps,
// either certain or drawn from a seeded generator with the domain's success probabilities
// (move: the move primitive's success; grasp: the item's grasp_success). Failures can be
// injected for tests, and what people say is queued for listen(). What a search sees is what
// the recognition module makes of a rendered camera frame of the location (robot/vision),
// seeded from the world's seed and the number of searches so far: runs are reproducible.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "inference/domain.hpp"
#include "inference/result.hpp"
#include "inference/state.hpp"
#include "inference/task/robot_port.hpp"
#include "robot/sim/truth.hpp"
#include "robot/vision/camera.hpp"

namespace situate::sim {

struct WorldSpec {
  std::string description;
  std::string robot_at;  // "" : the domain's home
  // Where each robot of a fleet starts, by name (a robot not named: robot_at).
  std::map<std::string, std::string> robots_at;
  // location -> the products there, once per unit ("soda", "soda": two sodas), in order
  std::map<std::string, std::vector<std::string>> contents;
  // What the human assistant says he placed (not the truth): the robot's starting beliefs, in
  // units (a report of three sodas: soda, soda.2, soda.3).
  std::vector<Placement> report;
  // The rest of the true world as facts (puddle(door), leaking(pipe)), besides the domain's
  // static facts; and what the robot knows at the start beyond the report (weather(dry)).
  std::vector<Term> facts;
  std::vector<Term> known;
  bool seeded_outcomes = false;  // false: every move and grasp succeeds
  std::uint64_t seed = 1;
};

// World files (robot/sim/worlds/*.json):
//   { "robot": {"at": "customer"}, "robots": {"b": {"at": "shelf2"}}, "contents": {"shelf1":
//   ["soup","beer",{"item":"soda","count":6}], ...},
//     "report": [{"item": "soda", "at": "shelf1", "count": 6}, ...],
//     "facts": ["puddle(door)"], "known": ["weather(dry)"],
//     "outcomes": "certain" | "seeded", "seed": 7 }
// Checked against schemas/world.schema.json first (the keys, their types, the outcomes); then
// every id must be one the domain knows (the contents products, not units); every fact is
// ground and of a predicate the domain speaks of (Domain::predicates).
Result<WorldSpec> parse_world(const nlohmann::json& j, const Domain& domain,
                              const std::string& source);
// The top-level keys parse_world reads; tests hold schemas/world.schema.json to them.
const std::set<std::string>& world_keys();
Result<WorldSpec> load_world_file(const std::string& path, const Domain& domain);

// The truth a world file starts: its contents and facts (with the domain's static ones), nobody
// in it yet (a robot's body joins when its SimWorld is made).
Truth initial_truth(const Domain& domain, const WorldSpec& spec);
// The robot a world has when none is named (situate-sim's default partition).
inline constexpr const char* kDefaultRobot = "golem";

class SimWorld : public RobotPort {
 public:
  // `camera`: what the robot's searches see through (robot/vision/camera.hpp); none: the exact
  // camera, which sees every package there (situate-sim passes the rendering one).
  // One robot, kDefaultRobot, alone in a truth of its own.
  SimWorld(const Domain& domain, const WorldSpec& spec,
           std::unique_ptr<vision::Camera> camera = nullptr);
  // The robot `name` in `truth`, which other robots may share: its body joins the truth where
  // the world says it starts, unless the truth has it already (a robot restarted finds its
  // body where it was left, holding what it held).
  SimWorld(const Domain& domain, WorldSpec spec, std::shared_ptr<TruthHost> truth, std::string name,
           std::unique_ptr<vision::Camera> camera = nullptr);

  // A move at once: depart() then arrive().
  RobotResult move(const std::string& location) override;
  // A move over time, in two halves: depart() decides whether the robot can go (the place
  // exists, no injected failure, the domain's success probability), arrive() puts it there.
  // Between the two the robot is still at the place it came from; a move that is stopped on
  // the way never arrives. travel_time() is the domain's time for the way from here
  // (Domain::travel x planning.time_per_distance, in seconds at time scale 1).
  RobotResult depart(const std::string& location);
  void arrive(const std::string& location);
  double travel_time(const std::string& location) const;
  SearchResult search(const std::string& item) override;
  RobotResult grasp(const std::string& item) override;
  RobotResult release(const std::string& item) override;
  // A domain skill: the primitive the domain performs with it (primitive_for_skill) changes
  // the true facts by its add and delete lists when its preconditions hold in the true world
  // (with the domain's success probability when outcomes are seeded); what it added is
  // reported as observed. The true world the preconditions read: the domain's static facts and
  // the world's facts as changed so far, robot_at(L), holding(A,I) and free(A), and
  // believed_at(I,L) for every item truly at L (the truth, in the words the domain's
  // primitives use for where items are).
  SkillResult skill(const std::string& name, const std::vector<Term>& args) override;
  RobotResult say(const std::string& text) override;
  RobotResult face(Emotion emotion, double intensity) override;
  ListenResult listen() override;
  std::optional<RobotWhereabouts> whereabouts() override;

  // What people do and say.
  void hear(Term content, OrderId order_id = {}) {
    heard_.push_back({std::move(content), std::move(order_id)});
  }
  void put(const std::string& item,
           const std::string& location);  // moves one unit if one is elsewhere
  // The next `times` calls of `command` (move, search, grasp, release) fail with `kind`;
  // with `arg`, only calls on that argument.
  void inject(const std::string& command, FailureKind kind, int times, const std::string& arg = "");

  // This robot's body, as the truth has it now.
  std::string robot_at() const;
  std::map<std::string, std::string> holding() const;
  std::vector<std::string> contents(const std::string& location) const;
  // What was released at a hand-over place (Domain::is_handover) and has left the world with
  // the person it was handed to, by item: how many times each was handed over.
  std::map<std::string, int> handed_over() const;
  // The true facts besides items at places: the domain's static facts and the world's, as the
  // robots' skills have changed them.
  std::vector<Term> facts() const;
  // The whole truth now, every robot's body with it.
  Truth truth() const;
  const std::string& name() const { return name_; }
  const std::vector<std::string>& log() const { return log_; }  // commands, e.g. move(shelf1)
  const std::vector<std::string>& said() const { return said_; }
  const std::vector<std::pair<Emotion, double>>& faces() const { return faces_; }
  // What the last search recognized, with confidences and image positions.
  const std::vector<vision::Recognized>& recognized() const { return recognized_; }
  // Writes every camera frame from now on as a PNG into `dir` ("" stops).
  void dump_frames(const std::string& dir) { camera_->dump_frames(dir); }

 private:
  struct Injection {
    std::string command, arg;
    FailureKind kind;
    int times;
  };
  bool injected(const std::string& command, const std::string& arg, FailureKind& kind);
  bool draw(double p);  // true with probability p (always, with certain outcomes)
  // Runs `f` on the truth and this robot's body in it, alone (TruthHost::transact).
  template <class F>
  auto with_truth(F f) const;
  FactBase true_knowledge(const Truth& t, const Body& me) const;
  double success_of(const Term& skill) const;
  void follow_effects(Truth& t, const Body& me, const Term& skill);
  std::vector<Term> facts_seen_here(const Truth& t, const Body& me) const;

  const Domain& domain_;
  WorldSpec spec_;  // its contents and facts are the truth's start, not the truth
  std::shared_ptr<TruthHost> truth_;
  std::string name_;
  std::mt19937_64 rng_;
  std::vector<Injection> injections_;
  std::deque<InputEvent> heard_;
  std::vector<std::string> log_, said_;
  std::vector<std::pair<Emotion, double>> faces_;
  std::unique_ptr<vision::Camera> camera_;
  std::uint64_t looks_ = 0;  // searches so far: with the seed, the frame's seed
  std::vector<vision::Recognized> recognized_;
};

}  // namespace situate::sim
