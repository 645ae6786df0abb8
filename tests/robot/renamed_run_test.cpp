// The paper's whole run on the supermarket with every name changed: places, items, categories,
// the assistant's actions, the observation predicate, primitives, goal actions, bonuses, tasks,
// situations and local variables are renamed in the shipped domain, task and world files (as
// data, by a consistent mapping) and loaded through the ordinary loaders. Nothing in the code
// knows the supermarket's words, so the run is the paper's run under the mapping.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "inference/task/command_registry.hpp"
#include "schemas/domain_io.hpp"
#include "schemas/json_io.hpp"
#include "tests/robot/run_support.hpp"

namespace situate {
namespace {

using nlohmann::json;

const std::map<std::string, std::string> kRename = {
    // places
    {"customer", "till"},
    {"shelf1", "aisle_a"},
    {"shelf2", "aisle_b"},
    {"shelf3", "aisle_c"},
    {"warehouse", "backroom"},
    // items and categories
    {"soda", "cola"},
    {"beer", "lager"},
    {"soup", "broth"},
    {"cereal", "muesli"},
    {"biscuits", "cookies"},
    {"drinks", "beverages"},
    {"food", "pantry"},
    {"bread", "bakery"},
    // the assistant's actions and what he leaves
    {"place", "stock"},
    {"misplace", "mistock"},
    {"on", "sits_on"},
    {"assistant", "clerk"},
    // primitives, their facts, goal actions, bonuses
    {"move", "go"},
    {"search", "look_for"},
    {"grasp", "pick"},
    {"release", "put"},
    {"found", "spotted"},
    {"delivered", "handed"},
    {"bring", "fetch"},
    {"rearrange", "reshelve"},
    {"beta", "b_serve"},
    {"gamma", "g_tidy"},
    // the task: tasks, situations, locals
    {"serve", "work"},
    {"fetch_item", "get_item"},
    {"restock_shelves", "tidy_backroom"},
    {"wait", "idle"},
    {"locate", "think"},
    {"go", "walk"},
    {"look", "peek"},
    {"take", "lift"},
    {"carry", "haul"},
    {"hand", "give"},
    {"sort", "arrange"},
    {"back", "return"},
    {"Item", "Thing"},
    {"Shelf", "Spot"}};

// Every identifier of `s` that the mapping names, replaced at once (so go -> walk never touches
// a move already renamed to go).
std::string rename(const std::string& s) {
  static const std::regex word("[A-Za-z_][A-Za-z0-9_]*");
  std::string out;
  std::size_t last = 0;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), word); it != std::sregex_iterator();
       ++it) {
    out += s.substr(last, static_cast<std::size_t>(it->position()) - last);
    const auto r = kRename.find(it->str());
    out += r == kRename.end() ? it->str() : r->second;
    last = static_cast<std::size_t>(it->position() + it->length());
  }
  return out + s.substr(last);
}

// Every string value but descriptions, skills and order statuses; keys only where they are names (a
// world's contents by place, the decision's bonuses), never the file format's own.
json renamed(const json& j, const std::string& key = "") {
  // A primitive's skill (grasp(I)) and an order's status (delivered) are the contracts' words.
  if (j.is_string())
    return key == "description" || key == "skill" || key == "order"
               ? j
               : json(rename(j.get<std::string>()));
  if (j.is_array()) {
    json out = json::array();
    for (const auto& e : j) out.push_back(renamed(e));
    return out;
  }
  if (j.is_object()) {
    const bool names = key == "contents" || key == "bonuses";
    json out = json::object();
    for (const auto& [k, v] : j.items()) out[names ? rename(k) : k] = renamed(v, k);
    return out;
  }
  return j;
}

std::vector<std::string> renamed_all(const std::vector<std::string>& v) {
  std::vector<std::string> out;
  out.reserve(v.size());
  for (const auto& s : v) out.push_back(rename(s));
  return out;
}

struct RenamedFiles {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("situate_renamed_" + std::to_string(::getpid()));
  RenamedFiles() {
    std::filesystem::create_directories(dir);
    write("domain.json", "inference/domains/supermarket/domain.json");
    write("task.json", "inference/domains/supermarket/task.json");
    write("world.json", "robot/sim/worlds/paper.json");
  }
  ~RenamedFiles() { std::filesystem::remove_all(dir); }
  void write(const std::string& name, const std::string& source) {
    auto j = read_json_file(testing::source_path(source));
    if (!j) throw std::runtime_error(j.error().str());
    std::ofstream(dir / name) << renamed(*j).dump(2);
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

TEST(RenamedRun, ThePapersWholeRunWithEveryNameChanged) {
  const RenamedFiles files;
  auto domain = load_domain_file(files.path("domain.json"));
  ASSERT_TRUE(domain) << domain.error().str();
  auto task = load_task_file(files.path("task.json"));
  ASSERT_TRUE(task) << task.error().str();
  ASSERT_FALSE(check_task_against_domain(*task, *domain, files.path("task.json")));
  auto spec = sim::load_world_file(files.path("world.json"), *domain);
  ASSERT_TRUE(spec) << spec.error().str();
  // The old words are gone from what the engine reads.
  ASSERT_FALSE(domain->primitive("move"));
  ASSERT_FALSE(domain->item("soda"));
  ASSERT_FALSE(task->task("serve"));

  sim::SimWorld world(*domain, *spec);
  RecordingSink sink;
  DialogueManager dm(*domain, *task, world, sink, WorldState{});
  for (const auto& [i, l] : std::vector<std::pair<std::string, std::string>>{
           {"soda", "shelf1"}, {"beer", "shelf1"}, {"soup", "shelf2"}, {"biscuits", "shelf3"}})
    world.hear(Term("report", {Term(rename(i)), Term(rename(l))}));
  world.hear(Term("request", {Term(rename("soda"))}), "order-1");
  ASSERT_EQ(dm.run(200), DmStatus::kWaitingForInput) << dm.error();

  const auto cycles = sink.all<CycleEvent>();
  ASSERT_EQ(cycles.size(), 2u);
  EXPECT_EQ(cycles[0].situation, rename("look"));
  EXPECT_EQ(testing::actions(cycles[0].result.diagnosis),
            renamed_all({"move(shelf3)", "place(biscuits)", "move(shelf2)", "misplace(soda)",
                         "move(shelf1)", "place(beer)", "misplace(soup)"}));
  EXPECT_EQ(testing::goals(cycles[0].result.decision),
            renamed_all({"rearrange(soup,shelf2)", "bring(soda,shelf2)"}));
  EXPECT_EQ(
      testing::labels(cycles[0].result.planning.plan),
      renamed_all({"move(shelf1)", "search(soup)", "grasp(soup)", "move(shelf2)", "release(soup)",
                   "search(soda)", "grasp(soda)", "move(customer)", "release(soda)"}));
  EXPECT_EQ(testing::goals(cycles[1].result.decision), renamed_all({"bring(soda,shelf3)"}));
  EXPECT_EQ(testing::situations(sink),
            renamed_all({"serve/wait", "serve/wait", "serve/wait", "serve/wait", "serve/wait",
                         "serve/fetch", "fetch_item/locate", "fetch_item/go", "fetch_item/look",
                         "fetch_item/take", "fetch_item/carry", "fetch_item/hand",
                         "fetch_item/delivered", "serve/wait"}));
  EXPECT_EQ(testing::emotions(sink),
            (std::vector<std::string>{"surprise", "sad", "happy", "angry", "happy", "happy"}));
  EXPECT_TRUE(world.contents(rename("customer")).empty());
  EXPECT_EQ(world.handed_over(), (std::map<std::string, int>{{rename("soda"), 1}}));
  EXPECT_EQ(world.contents(rename("shelf2")), renamed_all({"cereal", "soup"}));
  const auto orders = sink.all<OrderEvent>();
  ASSERT_EQ(orders.size(), 2u);
  EXPECT_EQ(orders[1].status, "delivered");
}

}  // namespace
}  // namespace situate
