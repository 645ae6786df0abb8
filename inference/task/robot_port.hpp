#pragma once
// The port through which the dialogue manager acts on a robot (the real Golem-III over DDS,
// or the simulated world). Every call is synchronous from the dialogue manager's point of
// view and returns promptly: an implementation that waits on hardware does so behind this
// interface, and one that cannot answer yet says so (listen) instead of blocking.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "inference/emotion.hpp"
#include "inference/failure.hpp"
#include "inference/task/order_id.hpp"
#include "inference/term.hpp"

namespace situate {

struct RobotResult {
  FailureKind failure = FailureKind::kNone;  // kNone: the command did what it was asked
  std::string detail;                        // why not, in plain words
  std::string arm;                           // grasp: the arm now holding the item
  bool ok() const { return failure == FailureKind::kNone; }
};

struct SearchResult : RobotResult {
  std::vector<std::string> seen;  // every item seen at the robot's location, as it is now
  // Facts seen at the robot's location that are not items on it (a puddle at the door,
  // leaking(pipe)): ground terms in the domain's words. Empty for a robot that sees only items.
  std::vector<Term> facts;
};

// The result of a skill the domain declares beyond the usual ones (RobotPort::skill): the
// outcome, and the facts the robot observed while doing it (ground terms in the domain's
// words, e.g. dry(door) after sweep(door)); they join what the dialogue manager knows.
struct SkillResult : RobotResult {
  std::vector<Term> observed;
};

// Something a person said or did that the robot heard: `request(soda)`, `report(soda,shelf1)`,
// `restock`, `shutdown`. An order carries the id the outside world tracks it by.
struct InputEvent {
  Term content;
  OrderId order_id;  // none when the input is not an order
};

// What the robot itself reports of where it is and what each arm holds.
struct RobotWhereabouts {
  std::string at;                              // a location of the domain ("" unknown)
  std::map<std::string, std::string> holding;  // arm -> item; arms not listed are free
};

struct ListenResult {
  bool heard = false;  // false: nothing yet; ask again later
  InputEvent event;
};

class RobotPort {
 public:
  virtual ~RobotPort() = default;
  // Goes to a location of the domain. Fails with kNavigationFailed (the robot stays where it
  // was). Moving to where the robot already is succeeds at once.
  virtual RobotResult move(const std::string& location) = 0;
  // Looks at the robot's location for `item` and reports everything seen there (with or
  // without the item). Fails with kNothingSeen when nothing at all is seen, with kNotFound
  // when other things are seen but not `item`. `item` == "" surveys: it fails only when
  // nothing is seen.
  virtual SearchResult search(const std::string& item) = 0;
  // Takes `item` from the robot's location into a free arm, naming the arm. Fails with
  // kNotGrasped (the item stays where it was), also when both arms are busy.
  virtual RobotResult grasp(const std::string& item) = 0;
  // Puts a held `item` down at the robot's location (hands it over at the customer).
  // Fails with kOther when the item is not held.
  virtual RobotResult release(const std::string& item) = 0;
  // Performs a skill the domain declares beyond the usual ones (sweep, inspect, open_door):
  // `name` and ground `args` as the domain's primitive binds them. Fails with kOther when the
  // robot has no such skill, or with whatever kind the robot reports. The default: a robot
  // without generic skills.
  virtual SkillResult skill(const std::string& name, const std::vector<Term>& args) {
    (void)args;
    SkillResult r;
    r.failure = FailureKind::kOther;
    r.detail = "this robot has no skill '" + name + "'";
    return r;
  }
  // Speaks; never fails on a working robot.
  virtual RobotResult say(const std::string& text) = 0;
  // Shows an emotion on the face at an intensity in 0..1; a dynamic gesture is a sequence of
  // calls with increasing intensity.
  virtual RobotResult face(Emotion emotion, double intensity) = 0;
  // The next thing heard, or heard == false when nothing is waiting. Never blocks.
  virtual ListenResult listen() = 0;
  // Where the robot says it is and what it holds, when it can tell that its report is
  // current (nullopt: it cannot, it is lost, or its latest report may predate the effect of
  // this port's last command). Never blocks. The dialogue manager takes this over its own
  // beliefs about the robot before each step (a place or a grip no command gave: the robot was
  // moved by hand, or commanded by someone else) and when help arrives (a robot that was lost
  // may have been restarted or moved).
  virtual std::optional<RobotWhereabouts> whereabouts() { return std::nullopt; }
};

}  // namespace situate
