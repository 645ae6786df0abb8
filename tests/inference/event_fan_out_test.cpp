// The fan-out hands every kind of event to each observer, in the order they were attached.
#include "inference/task/event_fan_out.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace situate {
namespace {

// Writes "NAME:KIND" into a shared journal for each event it hears.
class Journal final : public EventSink {
 public:
  Journal(std::string name, std::vector<std::string>& out) : name_(std::move(name)), out_(out) {}
  void on_situation(const SituationEvent& /*e*/) override { note("situation"); }
  void on_emotion(const EmotionChange& /*e*/) override { note("emotion"); }
  void on_cycle(const CycleEvent& /*e*/) override { note("cycle"); }
  void on_help(const HelpEvent& /*e*/) override { note("help"); }
  void on_order(const OrderEvent& e) override { note("order " + e.status); }
  void on_robot(const RobotEvent& e) override { note("robot " + e.command); }

 private:
  void note(const std::string& what) { out_.push_back(name_ + ":" + what); }
  std::string name_;
  std::vector<std::string>& out_;
};

// Hears orders only.
class Orders final : public EventObserver {
 public:
  void on_order(const OrderEvent& e) override { seen.push_back(e.order_id.str()); }
  std::vector<std::string> seen;
};

TEST(EventFanOut, EveryObserverHearsEveryEventInTheOrderAttached) {
  std::vector<std::string> journal;
  Journal first("a", journal), second("b", journal);
  Orders orders;
  EventFanOut fan;
  fan.attach(first);
  fan.attach(orders);
  fan.attach(second);
  fan.on_situation(SituationEvent{});
  fan.on_emotion(EmotionChange{});
  fan.on_cycle(CycleEvent{});
  fan.on_help(HelpEvent{});
  fan.on_order(OrderEvent{"7", Term("request", {Term("soda")}), "accepted", ""});
  fan.on_robot(RobotEvent{"move(shelf1)", FailureKind::kNone, ""});
  EXPECT_EQ(journal, (std::vector<std::string>{"a:situation", "b:situation", "a:emotion",
                                               "b:emotion", "a:cycle", "b:cycle", "a:help",
                                               "b:help", "a:order accepted", "b:order accepted",
                                               "a:robot move(shelf1)", "b:robot move(shelf1)"}));
  EXPECT_EQ(orders.seen, std::vector<std::string>{"7"});
}

TEST(EventFanOut, WithNoObserverEventsGoNowhere) {
  EventFanOut fan;
  fan.on_order(OrderEvent{"1", Term("request", {Term("soda")}), "accepted", ""});
  SUCCEED();
}

}  // namespace
}  // namespace situate
