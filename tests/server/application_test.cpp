// The application behind the facade, for real: the supermarket task on the paper's simulated
// world, a SQLite store in a temporary directory, the worker thread. The paper's run through
// the facade: reports, an order, two cycles, the order delivered; events reach the hub.
#include "server/application.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "server/metrics.hpp"
#include "server/stream_hub.hpp"
#include "storage/store.hpp"
#include "tests/support/paths.hpp"

namespace situate::server {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using ::testing::Contains;
using ::testing::HasSubstr;

struct Subscriber : StreamSubscriber {
  std::mutex mutex;
  std::vector<json> events;
  void deliver(std::shared_ptr<const std::string> m) override {
    std::lock_guard lk(mutex);
    events.push_back(json::parse(*m));
  }
  void shutdown() override {}
  std::vector<std::string> types() {
    std::lock_guard lk(mutex);
    std::vector<std::string> out;
    for (const auto& e : events) out.push_back(e["type"]);
    return out;
  }
};

class ApplicationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("situate-app-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    StoreSettings s;
    s.path = (dir_ / "test.db").string();
    auto store = Store::open(s);
    ASSERT_TRUE(store) << store.error().str();
    store_ = std::move(store).value();
    AppSettings a;
    a.domain_path = situate::testing::source_path("inference/domains/supermarket/domain.json");
    a.task_path = situate::testing::source_path("inference/domains/supermarket/task.json");
    a.world_path = situate::testing::source_path("robot/sim/worlds/paper.json");
    // The shipped worlds and one without soda anywhere (the robot runs out of hypotheses).
    std::filesystem::create_directories(dir_ / "worlds");
    std::filesystem::copy_file(situate::testing::source_path("robot/sim/worlds/paper.json"), dir_ / "worlds/paper.json");
    std::ofstream(dir_ / "worlds/nosoda.json") << R"({"robot": {"at": "customer"},
      "contents": {"shelf1": ["beer"], "shelf2": ["soup"], "shelf3": ["biscuits"], "warehouse": []},
      "report": [{"item": "soda", "at": "shelf1"}, {"item": "beer", "at": "shelf1"},
                 {"item": "soup", "at": "shelf2"}, {"item": "biscuits", "at": "shelf3"}]})";
    a.worlds_dir = (dir_ / "worlds").string();
    auto app = Application::create(a, *store_, hub_, &metrics_);
    ASSERT_TRUE(app) << app.error().str();
    app_ = std::move(app).value();
    hub_.join(sub_);
    app_->start();
  }
  void TearDown() override {
    app_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  // Polls the order until its status is final or the time is up.
  std::string wait_for_order(std::int64_t id, std::chrono::milliseconds timeout = 20s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    std::string status;
    while (std::chrono::steady_clock::now() < end) {
      app_->wait_idle(1s);
      store_->flush();
      const auto o = app_->get_order(id);
      if (!o.failure) status = o.value["status"];
      if (status == "delivered" || status == "failed") return status;
      std::this_thread::sleep_for(10ms);
    }
    return status;
  }

  void paper_report() {
    const auto r = app_->report({{"soda", "shelf1"}, {"beer", "shelf1"}, {"soup", "shelf2"}, {"biscuits", "shelf3"}});
    ASSERT_FALSE(r.failure);
    EXPECT_EQ(r.status, 202);
  }

  std::filesystem::path dir_;
  std::unique_ptr<Store> store_;
  StreamHub hub_;
  Metrics metrics_;
  std::shared_ptr<Subscriber> sub_ = std::make_shared<Subscriber>();
  std::unique_ptr<Application> app_;
};

TEST_F(ApplicationTest, ThePaperRunThroughTheFacade) {
  paper_report();
  const Outcome o = app_->place_order("soda", "kiosk", "kiosk-1");
  ASSERT_FALSE(o.failure) << o.failure->message;
  EXPECT_EQ(o.status, 202);
  const std::int64_t id = o.value["id"];
  EXPECT_EQ(wait_for_order(id), "delivered");

  const Outcome cycles = app_->list_cycles({});
  ASSERT_FALSE(cycles.failure);
  ASSERT_EQ(cycles.value["cycles"].size(), 2u) << cycles.value.dump();
  const std::int64_t first = cycles.value["cycles"][1]["id"];
  const Outcome c = app_->get_cycle(first);
  ASSERT_FALSE(c.failure);
  EXPECT_EQ(c.value["chosen"]["plan"][0], "move(shelf1)");
  EXPECT_TRUE(c.value.contains("trees"));

  const json state = json::parse(*app_->state_json());
  EXPECT_EQ(state["situation"]["situation"], "wait");
  EXPECT_EQ(state["robot"]["at"], "customer");
  const json world = app_->world();
  EXPECT_EQ(world["true"]["customer"], json::array({"soda"}));

  const auto types = sub_->types();
  for (const char* t : {"order", "situation", "cycle", "emotion", "robot"}) EXPECT_THAT(types, Contains(t)) << t;
  EXPECT_THAT(metrics_.text(), HasSubstr("situate_cycles_total{outcome=\"ok\"} 2"));
}

// A customer's words become an order; an assistant's become a report (operators only);
// words the domain does not know get the question back, and nothing is ordered.
TEST_F(ApplicationTest, SpeechIsInterpretedIntoOrdersAndReports) {
  paper_report();
  const Outcome asked = app_->speech("bring me a soda please", "kiosk", "kiosk-1");
  ASSERT_FALSE(asked.failure) << asked.failure->message;
  EXPECT_EQ(asked.status, 202);
  EXPECT_EQ(asked.value["meaning"], nlohmann::json::array({"request(soda)"}));
  ASSERT_EQ(asked.value["orders"].size(), 1u);
  EXPECT_EQ(wait_for_order(asked.value["orders"][0]["id"]), "delivered");

  const Outcome unclear = app_->speech("bring me a sodaa", "kiosk", "kiosk-1");
  ASSERT_TRUE(unclear.failure);
  EXPECT_EQ(unclear.status, 422);
  EXPECT_THAT(unclear.failure->message, ::testing::HasSubstr("'sodaa'"));
  EXPECT_EQ(app_->list_orders("", 100).value["orders"].size(), 1u) << "nothing was ordered";

  EXPECT_EQ(app_->speech("I put the beer on shelf one", "kiosk", "kiosk-1").status, 403);
  const Outcome told = app_->speech("I put the beer on shelf one", "operator", "op");
  EXPECT_EQ(told.status, 202);
  EXPECT_EQ(told.value["reported"], 1);
}

// How many is how many orders; saying where something is never orders (an operator's is a
// report, a kiosk's is refused); a question is answered from the robot's beliefs, 200, and
// orders nothing.
TEST_F(ApplicationTest, SpeechOrdersEachUnitReportsStatementsAndAnswersQuestions) {
  paper_report();
  ASSERT_TRUE(app_->wait_idle(5s));
  const auto orders = [&] { return app_->list_orders("", 100).value["orders"].size(); };

  const Outcome where = app_->speech("where is the soup?", "kiosk", "kiosk-1");
  ASSERT_FALSE(where.failure) << where.failure->message;
  EXPECT_EQ(where.status, 200);
  EXPECT_EQ(where.value["kind"], "question");
  EXPECT_EQ(where.value["meaning"], json::array({"where(soup)"}));
  EXPECT_EQ(where.value["answer"], "I believe the soup is at shelf2.");
  EXPECT_EQ(where.value["orders"], json::array());
  for (const char* q : {"do you have beer?", "is there any soda?"}) {
    const Outcome a = app_->speech(q, "kiosk", "kiosk-1");
    EXPECT_EQ(a.status, 200) << q;
    EXPECT_THAT(a.value["answer"].get<std::string>(), HasSubstr("I believe the")) << q;
    EXPECT_EQ(a.value["orders"], json::array()) << q;
  }
  EXPECT_EQ(orders(), 0u) << "a question orders nothing";

  const Outcome kiosk_says = app_->speech("the cereal is on shelf two", "kiosk", "kiosk-1");
  EXPECT_EQ(kiosk_says.status, 403);
  EXPECT_EQ(orders(), 0u) << "a statement orders nothing";
  const Outcome operator_says = app_->speech("the cereal is on shelf two", "operator", "op");
  EXPECT_EQ(operator_says.status, 202);
  EXPECT_EQ(operator_says.value["kind"], "report");
  EXPECT_EQ(operator_says.value["reported"], 1);
  EXPECT_EQ(orders(), 0u);

  const Outcome too_many = app_->speech("eleven sodas please", "kiosk", "kiosk-1");
  EXPECT_EQ(too_many.status, 422);
  EXPECT_EQ(orders(), 0u);

  const Outcome asked = app_->speech("could I get two sodas and a beer?", "kiosk", "kiosk-1");
  ASSERT_FALSE(asked.failure) << asked.failure->message;
  EXPECT_EQ(asked.status, 202);
  EXPECT_EQ(asked.value["kind"], "request");
  EXPECT_EQ(asked.value["meaning"], json::array({"request(soda)", "request(soda)", "request(beer)"}));
  ASSERT_EQ(asked.value["orders"].size(), 3u);
  std::vector<std::string> items;
  for (const auto& o : asked.value["orders"]) items.push_back(o["item"]);
  EXPECT_THAT(items, ::testing::ElementsAre("soda", "soda", "beer"));
  EXPECT_EQ(orders(), 3u);
}

// The stream announces a help request with the id an operator answers it by.
TEST_F(ApplicationTest, HelpEventsCarryTheIdToAnswerBy) {
  ASSERT_EQ(app_->reset("nosoda").status, 202);
  ASSERT_TRUE(app_->wait_idle(5s));
  const std::int64_t order = app_->place_order("soda", "kiosk", "kiosk-1").value["id"];
  json help;
  for (int i = 0; i < 400 && help.is_null(); ++i) {
    app_->wait_idle(1s);
    std::lock_guard lk(sub_->mutex);
    for (const auto& e : sub_->events)
      if (e["type"] == "help") help = e["payload"];
    if (help.is_null()) std::this_thread::sleep_for(10ms);
  }
  ASSERT_FALSE(help.is_null()) << "no help event";
  ASSERT_TRUE(help.contains("help_id")) << help.dump();
  const std::int64_t id = help["help_id"];
  const Outcome pending = app_->list_help("pending");
  ASSERT_EQ(pending.value["help"].size(), 1u) << pending.value.dump();
  EXPECT_EQ(pending.value["help"][0]["id"], id);
  EXPECT_EQ(pending.value["help"][0]["request_id"], help["request_id"]);
  const Outcome answered = app_->answer_help(id, Term("give_up"));
  EXPECT_FALSE(answered.failure) << answered.failure->message;
  EXPECT_EQ(wait_for_order(order), "failed");
}

TEST_F(ApplicationTest, UnknownThingsAreRefused) {
  EXPECT_EQ(app_->place_order("caviar", "kiosk", "kiosk-1").status, 400);
  EXPECT_EQ(app_->report({{"soda", "moon"}}).status, 400);
  EXPECT_EQ(app_->get_order(999).status, 404);
  EXPECT_EQ(app_->get_cycle(999).status, 404);
  EXPECT_EQ(app_->answer_help(999, Term("give_up")).status, 404);
  EXPECT_EQ(app_->reset("atlantis").status, 404);
}

// What the pages read: the supermarket's places, items and catalogue (every item: its
// domain file lists none).
TEST_F(ApplicationTest, TheDomainAsThePagesNeedIt) {
  const json d = app_->domain();
  EXPECT_EQ(d["name"], "supermarket");
  EXPECT_EQ(d["home"], "customer");
  EXPECT_EQ(d["arms"], json({"right", "left"}));
  ASSERT_EQ(d["places"].size(), 5u);
  EXPECT_EQ(d["places"][3], json({{"id", "shelf3"}, {"position", {3.0, 0.0}}}));
  EXPECT_EQ(d["categories"][0], json({{"id", "drinks"}, {"place", "shelf1"}}));
  ASSERT_EQ(d["items"].size(), 5u);
  EXPECT_EQ(d["items"][0], json({{"id", "soda"}, {"category", "drinks"}, {"label", "Soda"}}));
  EXPECT_EQ(d["catalogue"], d["items"]);
}

TEST_F(ApplicationTest, EmergencyStopHoldsTheRobot) {
  paper_report();
  ASSERT_TRUE(app_->wait_idle(5s));
  EXPECT_FALSE(app_->emergency_stop(true).failure);
  const std::int64_t id = app_->place_order("soda", "kiosk", "kiosk-1").value["id"];
  ASSERT_TRUE(app_->wait_idle(5s));
  std::this_thread::sleep_for(50ms);
  store_->flush();
  EXPECT_EQ(app_->get_order(id).value["status"], "accepted");
  EXPECT_EQ(json::parse(*app_->state_json())["emergency_stop"], true);
  EXPECT_FALSE(app_->emergency_stop(false).failure);
  EXPECT_EQ(wait_for_order(id), "delivered");
}

TEST_F(ApplicationTest, ResetStartsANewRunAndFailsPendingOrders) {
  const std::int64_t run = app_->health()["run_id"];
  EXPECT_FALSE(app_->emergency_stop(true).failure);
  const std::int64_t id = app_->place_order("soda", "kiosk", "kiosk-1").value["id"];
  EXPECT_EQ(app_->reset("paper").status, 202);
  ASSERT_TRUE(app_->wait_idle(5s));
  EXPECT_GT(app_->health()["run_id"].get<std::int64_t>(), run);
  const auto o = app_->get_order(id);
  EXPECT_EQ(o.value["status"], "failed");
  EXPECT_THAT(o.value["reason"].get<std::string>(), HasSubstr("reset"));
}

}  // namespace
}  // namespace situate::server
