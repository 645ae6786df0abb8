// The stream's observer: each event as {"type","time_ms","run_id","payload"} on the hub, the
// application's note on help events, and the count per type in the metrics.
#include "server/stream_publisher.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/metrics.hpp"
#include "server/stream_hub.hpp"

namespace situate::server {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

class Collector final : public StreamSubscriber {
 public:
  void deliver(std::shared_ptr<const std::string> message) override {
    std::lock_guard lk(mutex_);
    messages_.push_back(json::parse(*message));
  }
  void shutdown() override {}
  std::vector<json> messages() {
    std::lock_guard lk(mutex_);
    return messages_;
  }

 private:
  std::mutex mutex_;
  std::vector<json> messages_;
};

TEST(StreamPublisher, EachEventGoesOutWithItsTypeTimeAndRun) {
  StreamHub hub;
  auto collector = std::make_shared<Collector>();
  hub.join(collector);
  Metrics metrics;
  std::int64_t run = 3;
  StreamPublisher publisher(hub, &metrics, [&] { return run; });
  publisher.on_order(OrderEvent{"12", Term("request", {Term("soda")}), "accepted", ""});
  run = 4;
  publisher.on_robot(RobotEvent{"move(shelf1)", FailureKind::kNone, "arrived"});
  publisher.publish("order", {{"order_id", "13"}, {"status", "failed"}});
  hub.leave(collector.get());
  const auto m = collector->messages();
  ASSERT_EQ(m.size(), 3U);
  EXPECT_EQ(m[0]["type"], "order");
  EXPECT_EQ(m[0]["run_id"], 3);
  EXPECT_EQ(m[0]["payload"]["order_id"], "12");
  EXPECT_GT(m[0]["time_ms"].get<std::int64_t>(), 1700000000000);  // milliseconds since 1970
  EXPECT_EQ(m[1]["type"], "robot");
  EXPECT_EQ(m[1]["run_id"], 4);
  EXPECT_EQ(m[2]["payload"]["status"], "failed");
  EXPECT_THAT(metrics.text(), HasSubstr("situate_events_total{type=\"order\"} 2"));
}

TEST(StreamPublisher, AHelpEventCarriesWhatTheApplicationNotes) {
  StreamHub hub;
  auto collector = std::make_shared<Collector>();
  hub.join(collector);
  StreamPublisher publisher(
      hub, nullptr, [] { return std::int64_t{1}; },
      [](const HelpEvent& e, json& payload) {
        if (!e.answered) payload["help_id"] = 41;
      });
  HelpEvent raised;
  raised.request.id = 2;
  raised.request.question = Term("where", {Term("soda")});
  publisher.on_help(raised);
  HelpEvent answered = raised;
  answered.answered = true;
  publisher.on_help(answered);
  hub.leave(collector.get());
  const auto m = collector->messages();
  ASSERT_EQ(m.size(), 2U);
  EXPECT_EQ(m[0]["type"], "help");
  EXPECT_EQ(m[0]["payload"]["help_id"], 41);
  EXPECT_FALSE(m[1]["payload"].contains("help_id"));
}

}  // namespace
}  // namespace situate::server
