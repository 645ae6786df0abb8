#pragma once
// The port through which the dialogue manager reports what happens (storage logs it, the
// server streams it). Calls come on the dialogue manager's caller's thread, in the order
// things happen; an implementation must return promptly (queue, do not write to disk here)
// and must not call back into the dialogue manager.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "inference/cycle.hpp"
#include "inference/task/emotion_engine.hpp"
#include "inference/task/order_id.hpp"
#include "inference/task/task.hpp"

namespace situate {

// The dialogue manager entered a situation.
struct SituationEvent {
  std::string task;
  std::string situation;
  SituationKind kind = SituationKind::kSpeech;
  std::size_t depth = 0;  // 0: the main task
  std::string reason;     // why it is here (the arc taken, a resumption, ...)
};

// One daily-life inference cycle, run because `situation` lost its ground.
struct CycleEvent {
  int number = 1;  // within the current loss of ground
  std::string task;
  std::string situation;
  std::string trigger;  // what was not as expected
  CycleResult result;
};

// The help-recovery protocol: a request, and later its answer.
struct HelpRequest {
  std::uint64_t id = 0;
  std::string task;
  std::string situation;
  Term question;       // e.g. where(soda)
  std::string reason;  // why the robot cannot go on
};

struct HelpEvent {
  HelpRequest request;
  bool answered = false;
  Term answer;           // when answered: a fact such as at(soda,shelf3), or give_up
  bool expired = false;  // nobody answered in time: answered with give_up by the timeout
};

// An order's status: accepted, in_progress, delivered, failed.
struct OrderEvent {
  OrderId order_id;
  Term content;  // e.g. request(soda)
  std::string status;
  std::string reason;  // why it ended so, in plain words (always set for failed)
};

// A robot command and its outcome.
struct RobotEvent {
  std::string command;  // e.g. move(shelf1)
  FailureKind failure = FailureKind::kNone;
  std::string detail;
};

class EventSink {
 public:
  virtual ~EventSink() = default;
  // Every call below: on the dialogue manager's caller's thread, in the order things happen;
  // returns promptly (queue, never block on disk or network); must not throw (a sink that fails
  // keeps the failure to itself: the robot goes on); never calls back into the dialogue
  // manager. The event is valid only during the call: copy what is kept.

  // Each situation entered, the first of the main task included.
  virtual void on_situation(const SituationEvent& e) = 0;
  // Each change of the face: the emotion and its intensity, with the moment's reason.
  virtual void on_emotion(const EmotionChange& e) = 0;
  // Each inference cycle run, after it ran (stopped, or with no answer, too).
  virtual void on_cycle(const CycleEvent& e) = 0;
  // A help request when it is raised, and once more when it is answered or expires (answered,
  // expired); at most one is pending at a time.
  virtual void on_help(const HelpEvent& e) = 0;
  // Each change of an order's status; delivered and failed end it (failed always has a reason).
  virtual void on_order(const OrderEvent& e) = 0;
  // Each command given to the robot, once its outcome is known. (The server reports the
  // robot link's and reactive systems' changes through the same call: commands "link" and
  // "reactive".)
  virtual void on_robot(const RobotEvent& e) = 0;
};

// Keeps every event in order; for tests and for replay.
class RecordingSink : public EventSink {
 public:
  using Event =
      std::variant<SituationEvent, EmotionChange, CycleEvent, HelpEvent, OrderEvent, RobotEvent>;
  void on_situation(const SituationEvent& e) override { events_.emplace_back(e); }
  void on_emotion(const EmotionChange& e) override { events_.emplace_back(e); }
  void on_cycle(const CycleEvent& e) override { events_.emplace_back(e); }
  void on_help(const HelpEvent& e) override { events_.emplace_back(e); }
  void on_order(const OrderEvent& e) override { events_.emplace_back(e); }
  void on_robot(const RobotEvent& e) override { events_.emplace_back(e); }
  const std::vector<Event>& events() const { return events_; }

  template <class T>
  std::vector<T> all() const {
    std::vector<T> out;
    for (const auto& e : events_)
      if (const T* t = std::get_if<T>(&e)) out.push_back(*t);
    return out;
  }

 private:
  std::vector<Event> events_;
};

}  // namespace situate
