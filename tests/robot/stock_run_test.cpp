// A store with stock, in process (robot/sim/worlds/busy-store.json: six sodas on shelf1 and one
// the assistant left with the soup, four beers, five soups, three biscuits, no cereal): the
// robot serves order after order from the units it believes in, sees the misplaced soda when it
// fetches a soup and serves it too, and fails the order after the last soda, without help. And
// two sodas that are not where they were reported are found by the inference cycle over units.
#include <gtest/gtest.h>

#include <algorithm>

#include "inference/stock.hpp"
#include "robot/vision/sim_camera.hpp"
#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

int count(const std::vector<std::string>& v, const std::string& x) {
  return static_cast<int>(std::count(v.begin(), v.end(), x));
}

TEST(StockRun, EverySodaIsSoldOnceAndTheNextOrderFails) {
  testing::DomainRun run("supermarket", "inference/domains/supermarket/task.json",
                         "busy-store.json");
  const std::vector<std::string> ordered{"soda", "soup", "soda", "beer", "soda", "soda",
                                         "beer", "soda", "soda", "soda", "soda"};
  for (std::size_t i = 0; i < ordered.size(); ++i)
    run.world.hear(Term("request", {Term(ordered[i])}), "order-" + std::to_string(i + 1));
  EXPECT_EQ(run.dm.run(100000), DmStatus::kWaitingForInput) << run.dm.where().reason;

  std::map<std::string, std::string> ended;
  for (const auto& o : run.sink.all<OrderEvent>())
    if (o.status == "delivered" || o.status == "failed") ended[o.order_id.str()] = o.status;
  ASSERT_EQ(ended.size(), ordered.size());
  int delivered_sodas = 0;
  for (std::size_t i = 0; i < ordered.size(); ++i)
    if (ordered[i] == "soda" && ended["order-" + std::to_string(i + 1)] == "delivered")
      ++delivered_sodas;
  EXPECT_EQ(delivered_sodas, 7) << run.dump();  // every soda in the store, the misplaced one too
  EXPECT_EQ(ended["order-11"], "failed");       // the eighth soda: none is left
  EXPECT_EQ(ended["order-2"], "delivered");     // the soup, the beers
  EXPECT_EQ(ended["order-4"], "delivered");
  EXPECT_EQ(ended["order-7"], "delivered");
  EXPECT_TRUE(run.sink.all<HelpEvent>().empty());

  // The world agrees: seven sodas and two beers left with customers, none on a shelf.
  EXPECT_EQ(run.world.handed_over().at("soda"), 7);
  EXPECT_EQ(run.world.handed_over().at("beer"), 2);
  EXPECT_EQ(count(run.world.contents("shelf1"), "soda"), 0);
  EXPECT_EQ(count(run.world.contents("shelf2"), "soda"), 0);
  EXPECT_EQ(count(run.world.contents("shelf1"), "beer"), 2);
  EXPECT_EQ(count(run.world.contents("shelf2"), "soup"), 4);
  // So do the beliefs: no soda left, two beers on shelf1, seven units handed over.
  const auto stock = units_in_stock(run.domain, run.dm.state());
  EXPECT_EQ(stock.count("soda") ? stock.at("soda") : 0, 0);
  EXPECT_EQ(stock.at("beer"), 2);
  EXPECT_EQ(stock.at("soup"), 4);
  EXPECT_EQ(std::count_if(run.dm.state().handed_over.begin(), run.dm.state().handed_over.end(),
                          [](const std::string& u) { return product_of(u) == "soda"; }),
            7);
  // The robot never fetched from the customer point: no grasp there.
  std::string at = "customer";
  int grasps = 0;
  for (const auto& entry : run.world.log()) {
    if (entry.rfind("move(", 0) == 0) at = entry.substr(5, entry.size() - 6);
    if (entry.rfind("grasp(", 0) == 0) {
      ++grasps;
      EXPECT_NE(at, "customer") << entry;
    }
  }
  EXPECT_EQ(grasps, 10);
}

// The paper's first failure with two units: both sodas were reported on shelf1, the assistant
// put them on shelf3. The robot finds none at shelf1, the diagnosis places the two units where
// it has not looked, and both orders are served from where they truly are.
TEST(StockRun, TheCycleFindsUnitsThatAreNotWhereTheyWereReported) {
  const Domain domain = testing::shipped_domain("supermarket");
  sim::WorldSpec spec;
  spec.contents = {
      {"shelf1", {"beer"}}, {"shelf2", {"soup", "soup"}}, {"shelf3", {"biscuits", "soda", "soda"}}};
  spec.report = {{"soda", "shelf1"}, {"soda.2", "shelf1"}, {"beer", "shelf1"},
                 {"soup", "shelf2"}, {"soup.2", "shelf2"}, {"biscuits", "shelf3"}};
  const TaskStructure task = testing::shipped_task();
  sim::SimWorld world(domain, spec);
  RecordingSink sink;
  DialogueManager dm(domain, task, world, sink, testing::DomainRun::initial(spec));
  world.hear(Term("request", {Term("soda")}), "order-1");
  world.hear(Term("request", {Term("soda")}), "order-2");
  EXPECT_EQ(dm.run(100000), DmStatus::kWaitingForInput) << testing::dump(sink, dm);
  std::map<std::string, std::string> ended;
  for (const auto& o : sink.all<OrderEvent>()) ended[o.order_id.str()] = o.status;
  EXPECT_EQ(ended["order-1"], "delivered") << testing::dump(sink, dm);
  EXPECT_EQ(ended["order-2"], "delivered") << testing::dump(sink, dm);
  EXPECT_FALSE(sink.all<CycleEvent>().empty());
  EXPECT_TRUE(world.holding().empty())
      << testing::dump(sink, dm);  // the rearranged soda was put back
  EXPECT_TRUE(sink.all<HelpEvent>().empty());
  EXPECT_EQ(world.handed_over().at("soda"), 2);
  EXPECT_EQ(count(world.contents("shelf3"), "soda"), 0);
}

// Every shelf has been looked at when the requested soda is not where it was believed, so the
// diagnosis finds it can be nowhere; but the other soda, seen on shelf2, is as good: the
// customer gets that one instead of "we are out of soda".
TEST(StockRun, ARequestedUnitFoundNowhereIsServedByAnotherOfItsProduct) {
  const Domain domain = testing::shipped_domain("supermarket");
  sim::WorldSpec spec;
  spec.contents = {{"shelf1", {"beer"}}, {"shelf2", {"soup", "soda"}}, {"shelf3", {"biscuits"}}};
  spec.report = {{"soda", "shelf1"},
                 {"soda.2", "shelf2"},
                 {"beer", "shelf1"},
                 {"soup", "shelf2"},
                 {"biscuits", "shelf3"}};
  const TaskStructure task = testing::shipped_task();
  sim::SimWorld world(domain, spec);
  RecordingSink sink;
  DialogueManager dm(domain, task, world, sink, testing::DomainRun::initial(spec));
  world.hear(Term("request", {Term("biscuits")}), "order-1");  // shelf3 is looked at
  world.hear(Term("request", {Term("soup")}), "order-2");      // shelf2: the soup and a soda
  world.hear(Term("request", {Term("soda")}), "order-3");      // believed on shelf1: not there
  EXPECT_EQ(dm.run(100000), DmStatus::kWaitingForInput) << testing::dump(sink, dm);
  std::map<std::string, std::string> ended;
  for (const auto& o : sink.all<OrderEvent>()) ended[o.order_id.str()] = o.status;
  EXPECT_EQ(ended["order-3"], "delivered") << testing::dump(sink, dm);
  EXPECT_EQ(world.handed_over().at("soda"), 1);
  EXPECT_EQ(count(world.contents("shelf2"), "soda"), 0);
  EXPECT_TRUE(sink.all<HelpEvent>().empty());
}

// Perception counts: the rendering camera recognizes every package of an item in view, so six
// sodas on a shelf are six entries of what is seen.
TEST(StockRun, ASearchCountsTheUnitsItSees) {
  const Domain d = testing::shipped_domain("supermarket");
  sim::SimWorld world(d, testing::shipped_world("busy-store.json", d), vision::rendering_camera(d));
  const SearchResult r = world.move("shelf1").ok() ? world.search("soda") : SearchResult{};
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(count(r.seen, "soda"), 6) << r.detail;
  EXPECT_EQ(count(r.seen, "beer"), 4) << r.detail;
}

}  // namespace
}  // namespace situate
