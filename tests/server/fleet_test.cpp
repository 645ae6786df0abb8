// A fleet in one server (AppSettings::robots): three simulated robots in one world (a shared
// LocalTruth, as situate-sim --shared-truth shares it between processes), one order queue.
// Each order is served once, by the robot that comes free first; what is handed over is what
// was delivered, and the world's stock adds up. And the order queue's allocation on its own.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "inference/domain.hpp"
#include "robot/sim/truth.hpp"
#include "server/application.hpp"
#include "server/metrics.hpp"
#include "server/order_queue.hpp"
#include "server/setup.hpp"
#include "server/stream_hub.hpp"
#include "storage/store.hpp"
#include "tests/server/in_process_robot.hpp"
#include "tests/support/paths.hpp"

namespace situate::server {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

struct Recorder : StreamSubscriber {
  std::mutex mutex;
  std::vector<json> events;
  void deliver(std::shared_ptr<const std::string> m) override {
    std::lock_guard lk(mutex);
    events.push_back(json::parse(*m));
  }
  void shutdown() override {}
};

class FleetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("situate-fleet-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    StoreSettings s;
    s.path = (dir_ / "test.db").string();
    auto store = Store::open(s);
    ASSERT_TRUE(store) << store.error().str();
    store_ = std::move(store).value();
  }
  void TearDown() override {
    app_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  void start(const std::vector<std::string>& names, const std::string& world,
             int step_delay_ms = 2) {
    AppSettings a;
    a.domain_path = situate::testing::source_path("inference/domains/supermarket/domain.json");
    a.task_path = situate::testing::source_path("inference/domains/supermarket/task.json");
    a.world_path = situate::testing::source_path("robot/sim/worlds/" + world);
    a.worlds_dir = situate::testing::source_path("robot/sim/worlds");
    a.step_delay_ms = step_delay_ms;  // long enough for the others to be taken meanwhile
    auto setup = load_setup(a.domain_path, a.task_path, a.world_path);
    ASSERT_TRUE(setup) << setup.error().str();
    domain_ = std::make_unique<Domain>(setup->domain);
    truth_ = std::make_shared<sim::LocalTruth>(sim::initial_truth(*domain_, setup->world));
    for (const auto& n : names) {
      robots_.push_back(std::make_unique<testing::InProcessRobot>(a.domain_path, a.task_path,
                                                                  a.world_path, truth_, n));
      a.robots.push_back({n, robots_.back().get(), robots_.back().get(), ""});
    }
    auto app = Application::create(a, *store_, hub_, &metrics_);
    ASSERT_TRUE(app) << app.error().str();
    app_ = std::move(app).value();
    hub_.join(recorder_);
    app_->start();
  }

  // Waits until every order in `ids` has ended; their final statuses.
  std::map<std::int64_t, std::string> wait_for(const std::vector<std::int64_t>& ids) {
    std::map<std::int64_t, std::string> ended;
    const auto end = std::chrono::steady_clock::now() + 60s;
    while (ended.size() < ids.size() && std::chrono::steady_clock::now() < end) {
      app_->wait_idle(1s);
      for (auto id : ids) {
        const auto o = app_->get_order(id);
        if (o.failure) continue;
        const std::string st = o.value["status"];
        if (st == "delivered" || st == "failed") ended[id] = st;
      }
      std::this_thread::sleep_for(5ms);
    }
    return ended;
  }

  std::filesystem::path dir_;
  std::unique_ptr<Store> store_;
  StreamHub hub_;
  Metrics metrics_;
  std::shared_ptr<Recorder> recorder_ = std::make_shared<Recorder>();
  std::unique_ptr<Domain> domain_;
  std::shared_ptr<sim::LocalTruth> truth_;
  std::vector<std::unique_ptr<testing::InProcessRobot>> robots_;
  std::unique_ptr<Application> app_;
};

TEST_F(FleetTest, EveryOrderIsServedOnceAndTheStockAddsUp) {
  start({"a", "b", "c"}, "busy-store.json");
  const json robots = app_->robots()["robots"];
  ASSERT_EQ(robots.size(), 3u);
  EXPECT_EQ(robots[1]["name"], "b");
  ASSERT_TRUE(app_->state_json("c"));
  EXPECT_EQ(json::parse(*app_->state_json("c"))["robot"]["name"], "c");
  EXPECT_FALSE(app_->state_json("nobody"));

  const std::vector<std::string> items{"soda", "beer", "soup", "soda",     "soda",
                                       "beer", "soda", "soup", "biscuits", "soda"};
  std::vector<std::int64_t> ids;
  for (const auto& item : items) {
    const Outcome o = app_->place_order(item, "kiosk", "kiosk-1");
    ASSERT_FALSE(o.failure) << o.failure->message;
    ids.push_back(o.value["id"].get<std::int64_t>());
  }
  const auto ended = wait_for(ids);
  ASSERT_EQ(ended.size(), ids.size());
  std::map<std::string, int> delivered;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(ended.at(ids[i]), "delivered") << "order " << ids[i] << " (" << items[i] << ")";
    ++delivered[items[i]];
  }
  // Delivered = handed over, each unit once; handed over + left in the store = the start.
  sim::Truth t;
  truth_->transact([&](sim::Truth& now) { t = now; });
  EXPECT_EQ(t.handed_over, delivered);
  std::map<std::string, int> left;
  for (const auto& [place, units] : t.contents)
    for (const auto& u : units) ++left[u];
  for (const auto& [body, b] : t.bodies) EXPECT_TRUE(b.holding.empty()) << body;
  EXPECT_EQ(left["soda"] + t.handed_over["soda"], 7);
  EXPECT_EQ(left["beer"] + t.handed_over["beer"], 4);
  EXPECT_EQ(left["soup"] + t.handed_over["soup"], 5);

  // The work was shared: more than one robot delivered, and each delivery names its robot.
  std::set<std::string> served_by;
  {
    std::lock_guard lk(recorder_->mutex);
    for (const auto& e : recorder_->events)
      if (e["type"] == "order" && e["payload"].value("status", "") == "delivered") {
        ASSERT_TRUE(e.contains("robot")) << e.dump();
        served_by.insert(e["robot"].get<std::string>());
      }
  }
  EXPECT_GE(served_by.size(), 2u);
}

// Failover: the robot serving an order is lost mid-delivery; the order goes back to the queue
// and the other robot delivers it, once; the lost robot asks for help, gives the order up when
// it has gone, and what it says of it is a robot event, never the order's news.
TEST_F(FleetTest, ALostRobotsOrderIsDeliveredByAnother) {
  start({"a", "b"}, "busy-store.json", 30);
  const Outcome o = app_->place_order("soup", "kiosk", "kiosk-1");
  ASSERT_FALSE(o.failure);
  const std::int64_t id = o.value["id"].get<std::int64_t>();
  std::string first;
  for (int i = 0; i < 2000 && first.empty(); ++i) {
    const auto g = app_->get_order(id);
    if (!g.failure && g.value.contains("queue") && g.value["queue"]["robot"].is_string())
      first = g.value["queue"]["robot"].get<std::string>();
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_FALSE(first.empty()) << "no robot took the order";
  robots_[first == "a" ? 0 : 1]->set_lost(true);
  const auto ended = wait_for({id});
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended.at(id), "delivered");
  sim::Truth t;
  truth_->transact([&](sim::Truth& now) { t = now; });
  EXPECT_EQ(t.handed_over["soup"], 1);
  std::set<std::string> delivered_by;
  int failed = 0;
  {
    std::lock_guard lk(recorder_->mutex);
    for (const auto& e : recorder_->events)
      if (e["type"] == "order" && e["payload"].value("order_id", "") == std::to_string(id)) {
        if (e["payload"].value("status", "") == "delivered") delivered_by.insert(e["robot"]);
        if (e["payload"].value("status", "") == "failed") ++failed;
      }
  }
  EXPECT_EQ(delivered_by, (std::set<std::string>{first == "a" ? "b" : "a"}));
  EXPECT_EQ(failed, 0);
  // The lost robot asked for help about itself, by its name.
  store_->flush();
  const auto help = store_->help().list({});
  ASSERT_TRUE(help) << help.error().str();
  std::set<std::string> questions;
  for (const auto& h : *help) questions.insert(h.question);
  EXPECT_TRUE(questions.count("check(" + first + ")")) << ::testing::PrintToString(questions);
}

// The queue alone: the robot that asks first takes the oldest order; a report reaches every
// robot; the wait of an order shares the line among the robots as each comes free.
TEST(OrderQueueFleet, TheRobotFreeFirstTakesTheOldestAndEveryRobotHearsAReport) {
  const Domain d = situate::testing::shipped_domain("supermarket");
  OrderQueue q(d, {"a", "b"});
  q.believe("a", {{"soda", 5}, {"beer", 5}}, {{"soda", "shelf1"}, {"beer", "shelf1"}}, {});
  for (std::int64_t id = 1; id <= 4; ++id) {
    q.push({id, "soda"});
    q.hear({Term("request", {Term("soda")}), OrderId::stored(id)});
  }
  q.hear({Term("report", {Term("beer"), Term("shelf2")}), {}});
  // Each robot hears the report first, then an order of its own.
  for (const char* r : {"b", "a"}) {
    auto e = q.inbox(r).next();
    ASSERT_TRUE(e);
    EXPECT_EQ(e->content.str(), "report(beer,shelf2)") << r;
  }
  EXPECT_EQ(q.inbox("b").next()->order_id.number(), 1);
  EXPECT_EQ(q.inbox("a").next()->order_id.number(), 2);
  EXPECT_EQ(q.serving_robot(1), "b");
  EXPECT_EQ(q.serving_robot(2), "a");
  EXPECT_EQ(q.place(2)["robot"], "a");
  // Two robots busy with one delivery each: order 3 waits one delivery, order 4 as long, not
  // two (one robot alone would make 4 wait three).
  const double one = q.place(3)["estimated_wait_s"].get<double>();
  EXPECT_GT(one, 0.0);
  EXPECT_DOUBLE_EQ(q.place(4)["estimated_wait_s"].get<double>(), one);
  EXPECT_EQ(q.place(4)["ahead"], 3);
  std::string item;
  EXPECT_EQ(q.cancel(1, item), OrderQueue::Cancel::kServed);
  EXPECT_EQ(q.cancel(3, item), OrderQueue::Cancel::kCancelled);
  EXPECT_EQ(q.inbox("b").next()->order_id.number(), 4);  // 3 was cancelled while it waited
  EXPECT_FALSE(q.inbox("a").next());
}

// Failover goes only to a robot that can serve: a robot alone, or with every other robot lost,
// keeps its order (it asks for help about it, as the paper's robot does).
TEST(OrderQueueFleet, AnOrderIsRequeuedOnlyWhenAnotherRobotCanServe) {
  const Domain d = situate::testing::shipped_domain("supermarket");
  OrderQueue alone(d, {"golem"});
  alone.push({1, "soda"});
  alone.hear({Term("request", {Term("soda")}), OrderId::stored(1)});
  ASSERT_TRUE(alone.inbox("golem").next());
  EXPECT_FALSE(alone.requeue("golem"));
  EXPECT_EQ(alone.serving_robot(1), "golem");

  OrderQueue two(d, {"a", "b"});
  two.push({1, "soda"});
  two.hear({Term("request", {Term("soda")}), OrderId::stored(1)});
  ASSERT_TRUE(two.inbox("a").next());
  two.set_available("b", false);
  EXPECT_FALSE(two.requeue("a"));  // b is lost too
  two.set_available("b", true);
  EXPECT_EQ(two.requeue("a"), 1);
  EXPECT_TRUE(two.withdrawn("a", 1));
  EXPECT_EQ(two.inbox("b").next()->order_id.number(), 1);
  EXPECT_EQ(two.serving_robot(1), "b");
}

}  // namespace
}  // namespace situate::server
