#pragma once
// One sink that hands every event to the observers attached to it, in the order they were
// attached, as BehaviorTree.CPP attaches its loggers to a tree: the dialogue manager speaks to
// one sink, and what listens (the event log, the stream, the metrics) is chosen where the
// program is wired. Each observer keeps EventSink's contract, so the fan-out does too.
#include <vector>

#include "inference/task/event_sink.hpp"

namespace situate {

class EventFanOut final : public EventSink {
 public:
  // `observer` must outlive the fan-out; it hears each event after those attached before it.
  void attach(EventSink& observer) { observers_.push_back(&observer); }

  void on_situation(const SituationEvent& e) override {
    for (EventSink* o : observers_) o->on_situation(e);
  }
  void on_emotion(const EmotionChange& e) override {
    for (EventSink* o : observers_) o->on_emotion(e);
  }
  void on_cycle(const CycleEvent& e) override {
    for (EventSink* o : observers_) o->on_cycle(e);
  }
  void on_help(const HelpEvent& e) override {
    for (EventSink* o : observers_) o->on_help(e);
  }
  void on_order(const OrderEvent& e) override {
    for (EventSink* o : observers_) o->on_order(e);
  }
  void on_robot(const RobotEvent& e) override {
    for (EventSink* o : observers_) o->on_robot(e);
  }

 private:
  std::vector<EventSink*> observers_;
};

// An observer that hears only some kinds of event: the others do nothing.
class EventObserver : public EventSink {
 public:
  void on_situation(const SituationEvent& /*e*/) override {}
  void on_emotion(const EmotionChange& /*e*/) override {}
  void on_cycle(const CycleEvent& /*e*/) override {}
  void on_help(const HelpEvent& /*e*/) override {}
  void on_order(const OrderEvent& /*e*/) override {}
  void on_robot(const RobotEvent& /*e*/) override {}
};

}  // namespace situate
