// The application behind the facade, for real: the supermarket task on the paper's simulated
// world (in the test's process, given as any robot is), a SQLite store in a temporary
// directory, the worker. The paper's run through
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
#include "tests/server/in_process_robot.hpp"
#include "tests/support/paths.hpp"

namespace situate::server {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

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
    std::filesystem::copy_file(situate::testing::source_path("robot/sim/worlds/paper.json"),
                               dir_ / "worlds/paper.json");
    std::ofstream(dir_ / "worlds/nosoda.json") << R"({"robot": {"at": "customer"},
      "contents": {"shelf1": ["beer"], "shelf2": ["soup"], "shelf3": ["biscuits"], "warehouse": []},
      "report": [{"item": "soda", "at": "shelf1"}, {"item": "beer", "at": "shelf1"},
                 {"item": "soup", "at": "shelf2"}, {"item": "biscuits", "at": "shelf3"}]})";
    a.worlds_dir = (dir_ / "worlds").string();
    a.help_timeout_s = help_timeout_s_;
    if (counter_) {
      // The supermarket with a counter where deliveries stay: no hand-over place.
      std::ifstream in(a.domain_path);
      json domain = json::parse(in);
      domain["robot"].erase("handover");
      a.domain_path = (dir_ / "counter-domain.json").string();
      std::ofstream(a.domain_path) << domain.dump(2);
    }
    if (!expect_lost_) {
      // The supermarket's task without its arcs for lost(Item): an item the cycles find
      // nowhere calls for help instead of ending the order.
      std::ifstream in(a.task_path);
      json task = json::parse(in);
      for (auto& t : task["tasks"])
        for (auto& sit : t["situations"])
          if (sit.contains("arcs")) {
            json kept = json::array();
            for (auto& arc : sit["arcs"])
              if (arc["expect"] != "lost(Item)") kept.push_back(arc);
            sit["arcs"] = kept;
          }
      a.task_path = (dir_ / "task-help.json").string();
      std::ofstream(a.task_path) << task.dump(2);
    }
    robot_ = std::make_unique<testing::InProcessRobot>(a.domain_path, a.task_path, a.world_path);
    a.outside_robot = robot_.get();
    a.outside_control = robot_.get();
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
    const auto r = app_->report(
        {{"soda", "shelf1"}, {"beer", "shelf1"}, {"soup", "shelf2"}, {"biscuits", "shelf3"}});
    ASSERT_FALSE(r.failure);
    EXPECT_EQ(r.status, 202);
  }

  // The first help event's payload (waits up to `tries` x about 10 ms).
  json wait_for_help(int tries = 400) {
    json help;
    for (int i = 0; i < tries && help.is_null(); ++i) {
      app_->wait_idle(1s);
      {
        std::lock_guard lk(sub_->mutex);
        for (const auto& e : sub_->events)
          if (e["type"] == "help" && help.is_null()) help = e["payload"];
      }
      if (help.is_null()) std::this_thread::sleep_for(10ms);
    }
    return help;
  }

  bool expect_lost_ = true;  // the shipped task; false: without its lost(Item) arcs
  bool counter_ = false;     // the shipped domain; true: without its hand-over place
  int help_timeout_s_ = 300;
  std::filesystem::path dir_;
  std::unique_ptr<Store> store_;
  StreamHub hub_;
  Metrics metrics_;
  std::shared_ptr<Subscriber> sub_ = std::make_shared<Subscriber>();
  std::unique_ptr<testing::InProcessRobot> robot_;  // outlives app_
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
  EXPECT_EQ(world["true"]["customer"], json::array())
      << "the customer took the soda: it left the store";
  EXPECT_EQ(world["handed_over"], json({{"soda", 1}}));

  const auto types = sub_->types();
  for (const char* t : {"order", "situation", "cycle", "emotion", "robot"})
    EXPECT_THAT(types, Contains(t)) << t;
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

  // The paper's store has one soda: two are refused at once, and nothing is ordered.
  const Outcome two = app_->speech("could I get two sodas and a beer?", "kiosk", "kiosk-1");
  ASSERT_TRUE(two.failure);
  EXPECT_EQ(two.status, 409);
  EXPECT_EQ(two.failure->code, "out_of_stock");
  EXPECT_THAT(two.failure->message, HasSubstr("only 1 is left for you, not 2"));
  EXPECT_EQ(orders(), 0u);

  const Outcome asked = app_->speech("could I get a soda and a beer?", "kiosk", "kiosk-1");
  ASSERT_FALSE(asked.failure) << asked.failure->message;
  EXPECT_EQ(asked.status, 202);
  EXPECT_EQ(asked.value["kind"], "request");
  EXPECT_EQ(asked.value["meaning"], json::array({"request(soda)", "request(beer)"}));
  EXPECT_EQ(orders(), 2u);
}

// Where deliveries stay in the world (no hand-over place: a counter), how many is how many
// orders.
class ApplicationCounterTest : public ApplicationTest {
 protected:
  ApplicationCounterTest() { counter_ = true; }
};

TEST_F(ApplicationCounterTest, HowManyIsHowManyOrders) {
  paper_report();
  ASSERT_TRUE(app_->wait_idle(5s));
  const Outcome asked = app_->speech("could I get two sodas and a beer?", "kiosk", "kiosk-1");
  ASSERT_FALSE(asked.failure) << asked.failure->message;
  EXPECT_EQ(asked.status, 202);
  EXPECT_EQ(asked.value["meaning"],
            json::array({"request(soda)", "request(soda)", "request(beer)"}));
  ASSERT_EQ(asked.value["orders"].size(), 3u);
  std::vector<std::string> items;
  for (const auto& o : asked.value["orders"]) items.push_back(o["item"]);
  EXPECT_THAT(items, ::testing::ElementsAre("soda", "soda", "beer"));
  for (const auto& o : asked.value["orders"]) EXPECT_EQ(wait_for_order(o["id"]), "delivered");
}

// A task that does not expect lost(I) asks for help when the cycles find the item nowhere.
class ApplicationHelpTest : public ApplicationTest {
 protected:
  ApplicationHelpTest() { expect_lost_ = false; }
};

class ApplicationHelpTimeoutTest : public ApplicationTest {
 protected:
  ApplicationHelpTimeoutTest() {
    expect_lost_ = false;
    help_timeout_s_ = 1;
  }
};

// The stream announces a help request with the id an operator answers it by.
TEST_F(ApplicationHelpTest, HelpEventsCarryTheIdToAnswerBy) {
  ASSERT_EQ(app_->reset("nosoda").status, 202);
  ASSERT_TRUE(app_->wait_idle(5s));
  const std::int64_t order = app_->place_order("soda", "kiosk", "kiosk-1").value["id"];
  const json help = wait_for_help();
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
  EXPECT_EQ(o.value["sentence"],
            "Sorry, your order for the soda was dropped when the store was reset.");
}

// Help that nobody answers does not stall the store: the request expires after
// help_timeout_s, the order that needed it fails with the reason, a late answer is refused, and
// the robot serves the next order.
TEST_F(ApplicationHelpTimeoutTest, HelpThatNobodyAnswersExpires) {
  ASSERT_EQ(app_->reset("nosoda").status, 202);
  ASSERT_TRUE(app_->wait_idle(5s));
  const std::int64_t order = app_->place_order("soda", "kiosk", "kiosk-1").value["id"];
  const Outcome next = app_->place_order("beer", "kiosk", "kiosk-2");
  ASSERT_FALSE(next.failure) << next.failure->message;
  const json help = wait_for_help();
  ASSERT_FALSE(help.is_null()) << "no help event";
  EXPECT_EQ(help["timeout_s"], 1);
  EXPECT_EQ(wait_for_order(order, 10s), "failed");
  const auto o = app_->get_order(order);
  EXPECT_THAT(o.value["reason"].get<std::string>(), HasSubstr("was not answered within 1 s"))
      << o.value.dump();
  // The customer reads the task's words for giving up, not the trace.
  EXPECT_EQ(o.value["sentence"], "Sorry, I could not bring you the soda.") << o.value.dump();
  const Outcome list = app_->list_help("expired");
  ASSERT_EQ(list.value["help"].size(), 1u) << list.value.dump();
  EXPECT_GE(list.value["help"][0]["waited_s"].get<double>(), 1.0);
  const Outcome late = app_->answer_help(help["help_id"], parse_term("at(soda,shelf3)").value());
  ASSERT_TRUE(late.failure);
  EXPECT_EQ(late.status, 409);
  EXPECT_EQ(late.failure->code, "expired");
  EXPECT_EQ(wait_for_order(next.value["id"]), "delivered");
}

// An item the cycles prove can be nowhere ends its order with the reason (the shipped task
// expects lost(Item)); no help is asked, and the next order is served.
TEST_F(ApplicationTest, AnItemFoundNowhereEndsItsOrderAndTheNextIsServed) {
  ASSERT_EQ(app_->reset("nosoda").status, 202);
  ASSERT_TRUE(app_->wait_idle(5s));
  const Outcome soda = app_->place_order("soda", "kiosk", "kiosk-1");
  ASSERT_FALSE(soda.failure) << soda.failure->message << " (the report says soda is on shelf1)";
  const Outcome beer = app_->place_order("beer", "kiosk", "kiosk-2");
  ASSERT_FALSE(beer.failure);
  EXPECT_EQ(wait_for_order(soda.value["id"]), "failed");
  EXPECT_THAT(app_->get_order(soda.value["id"]).value["reason"].get<std::string>(),
              HasSubstr("nowhere"));
  EXPECT_EQ(app_->get_order(soda.value["id"]).value["sentence"], "Sorry, we are out of soda.");
  EXPECT_EQ(wait_for_order(beer.value["id"]), "delivered");
  EXPECT_EQ(app_->get_order(beer.value["id"]).value["sentence"], "Here is your beer. Enjoy!");
  for (const json& o : app_->list_orders("", 10).value["orders"])
    EXPECT_THAT(o["sentence"].get<std::string>(), Not(HasSubstr("met by"))) << o.dump();
  EXPECT_EQ(app_->list_help("").value["help"].size(), 0u);
  // The robot now believes the soda is nowhere: a new order for it is refused at once.
  const Outcome again = app_->place_order("soda", "kiosk", "kiosk-1");
  EXPECT_EQ(again.status, 409);
  EXPECT_EQ(again.failure->code, "out_of_stock");
}

// One soda in the store: a second order while the first waits is out of stock at once (the
// soda is promised), and so is a third after the first is delivered (it left with the
// customer); the robot never fetches from the customer point.
TEST_F(ApplicationTest, TheOnlySodaIsPromisedThenGone) {
  paper_report();
  const Outcome first = app_->place_order("soda", "kiosk", "kiosk-1");
  ASSERT_FALSE(first.failure) << first.failure->message;
  const Outcome second = app_->place_order("soda", "kiosk", "kiosk-2");
  ASSERT_TRUE(second.failure);
  EXPECT_EQ(second.status, 409);
  EXPECT_EQ(second.failure->code, "out_of_stock");
  EXPECT_THAT(second.failure->message, HasSubstr("promised"));
  EXPECT_EQ(wait_for_order(first.value["id"]), "delivered");
  const Outcome third = app_->place_order("soda", "kiosk", "kiosk-2");
  ASSERT_TRUE(third.failure);
  EXPECT_THAT(third.failure->message, HasSubstr("none is left"));
  const json world = app_->world();
  for (const auto& [place, items] : world["true"].items())
    EXPECT_THAT(items, ::testing::Not(Contains("soda"))) << place;
  EXPECT_EQ(world["handed_over"]["soda"], 1);
  EXPECT_EQ(app_->list_orders("", 100).value["orders"].size(), 1u)
      << "refused orders are not recorded";
}

// Every unit sold: the robot's beliefs are empty and mean none is left, so the report does not
// come back as stock (found by tests/soak/soak.py: every later order was accepted, and failed).
TEST_F(ApplicationTest, SoldOutEveryOrderIsRefused) {
  paper_report();
  for (const char* item : {"soda", "beer", "soup", "biscuits", "cereal"}) {
    const Outcome o = app_->place_order(item, "kiosk", "kiosk-1");
    ASSERT_FALSE(o.failure) << item << ": " << o.failure->message;
    ASSERT_EQ(wait_for_order(o.value["id"]), "delivered") << item;
  }
  EXPECT_TRUE(app_->world()["believed"].empty()) << app_->world()["believed"];
  for (const char* item : {"soda", "beer", "soup", "biscuits", "cereal"}) {
    const Outcome o = app_->place_order(item, "kiosk", "kiosk-1");
    ASSERT_TRUE(o.failure) << item << " was accepted";
    EXPECT_EQ(o.status, 409) << item;
    EXPECT_THAT(o.failure->message, HasSubstr("none is left")) << item;
  }
}

// Orders are served in the order they came; each shows its place in the queue and a wait
// estimated from the domain's times; an operator cancels one that waits, not one being served.
TEST_F(ApplicationTest, TheQueueIsVisibleAndAnOperatorCancels) {
  EXPECT_FALSE(app_->emergency_stop(true).failure);  // nothing is served while we look
  std::vector<std::int64_t> ids;
  for (const char* item : {"beer", "soup", "biscuits"}) {
    const Outcome o = app_->place_order(item, "kiosk", "kiosk-1");
    ASSERT_FALSE(o.failure) << item << ": " << o.failure->message;
    ids.push_back(o.value["id"]);
    EXPECT_EQ(o.value["queue"]["position"], ids.size()) << o.value.dump();
  }
  ASSERT_TRUE(app_->wait_idle(5s));
  const json q1 = app_->get_order(ids[0]).value["queue"];
  const json q2 = app_->get_order(ids[1]).value["queue"];
  const json q3 = app_->get_order(ids[2]).value["queue"];
  EXPECT_EQ(q1["ahead"], 0);
  EXPECT_EQ(q3["ahead"], 2);
  // beer from shelf1 and back: 1 + 1 (search) + 5 (grasp) + 1 + 1 (release), as the domain times
  // them.
  EXPECT_DOUBLE_EQ(q2["estimated_wait_s"].get<double>(), 9.0) << q2.dump();
  EXPECT_GT(q3["estimated_wait_s"].get<double>(), q2["estimated_wait_s"].get<double>());

  const Outcome cancelled = app_->cancel_order(ids[1]);
  ASSERT_FALSE(cancelled.failure) << cancelled.failure->message;
  EXPECT_EQ(cancelled.value["status"], "failed");
  EXPECT_THAT(cancelled.value["reason"].get<std::string>(), HasSubstr("cancelled"));
  EXPECT_THAT(cancelled.value["sentence"].get<std::string>(), HasSubstr("was cancelled."));
  EXPECT_EQ(app_->get_order(ids[2]).value["queue"]["position"], 2);
  EXPECT_EQ(app_->cancel_order(ids[1]).status, 409);
  EXPECT_EQ(app_->cancel_order(999).status, 404);

  EXPECT_FALSE(app_->emergency_stop(false).failure);
  EXPECT_EQ(wait_for_order(ids[0]), "delivered");
  EXPECT_EQ(wait_for_order(ids[2]), "delivered");
  EXPECT_EQ(app_->get_order(ids[1]).value["status"], "failed");
  EXPECT_FALSE(app_->world()["handed_over"].contains("soup"))
      << "a cancelled order is never served";
  EXPECT_FALSE(app_->get_order(ids[2]).value.contains("queue"))
      << "an order that ended has left the queue";
}

}  // namespace
}  // namespace situate::server
