#pragma once
// Shared helpers for the runs of the dialogue manager against the simulated world.
#include <sstream>
#include <string>
#include <vector>

#include "inference/task/dialogue_manager.hpp"
#include "robot/sim/world.hpp"
#include "schemas/task_io.hpp"
#include "tests/support/paths.hpp"

namespace situate::testing {

inline TaskStructure shipped_task() {
  auto t = load_task_file(source_path("inference/domains/supermarket/task.json"));
  if (!t) throw std::runtime_error(t.error().str());
  return std::move(t).value();
}

// The shipped task without the arcs that expect `pattern` (lost(Item): an item found nowhere
// then calls for help).
inline TaskStructure shipped_task_without(const std::string& pattern) {
  TaskStructure t = shipped_task();
  for (auto& task : t.tasks)
    for (auto& s : task.situations)
      std::erase_if(s.arcs, [&](const Arc& a) { return a.expectation.pattern.str() == pattern; });
  return t;
}

inline sim::WorldSpec shipped_world(const std::string& file, const Domain& d) {
  auto w = sim::load_world_file(source_path("robot/sim/worlds/" + file), d);
  if (!w) throw std::runtime_error(w.error().str());
  return std::move(w).value();
}

// What a run did, for a failing test's message: situations, emotions, cycles, help, orders,
// robot commands, and where the dialogue manager is.
inline std::string dump(const RecordingSink& sink, const DialogueManager& dm) {
  std::ostringstream out;
  for (const auto& e : sink.events()) {
    if (auto* s = std::get_if<SituationEvent>(&e))
      out << "situation " << s->task << "/" << s->situation << ": " << s->reason << "\n";
    if (auto* m = std::get_if<EmotionChange>(&e))
      out << "emotion " << to_string(m->to) << " " << m->intensity << ": " << m->reason << "\n";
    if (auto* c = std::get_if<CycleEvent>(&e)) {
      out << "cycle " << c->number << ": " << c->trigger << "\n  plan:";
      for (const auto& s : c->result.planning.plan.steps) out << " " << s.label;
      out << "\n";
    }
    if (auto* h = std::get_if<HelpEvent>(&e))
      out << "help " << h->request.question.str() << " answered=" << h->answered << " "
          << h->request.reason << "\n";
    if (auto* o = std::get_if<OrderEvent>(&e))
      out << "order " << o->order_id.str() << " " << o->status << "\n";
    if (auto* r = std::get_if<RobotEvent>(&e))
      out << "  robot " << r->command << " " << to_string(r->failure) << " " << r->detail << "\n";
  }
  out << "status " << to_string(dm.status()) << " where " << dm.where().situation << ": "
      << dm.where().reason << "\n";
  return out.str();
}

// A dialogue manager on the supermarket task against a simulated world.
struct SimRun {
  Domain domain = shipped_domain("supermarket");
  TaskStructure task = shipped_task();
  sim::SimWorld world;
  RecordingSink sink;
  DialogueManager dm;

  explicit SimRun(const std::string& world_file)
      : SimRun(shipped_world(world_file, shipped_domain("supermarket"))) {}
  explicit SimRun(sim::WorldSpec spec, DialogueOptions options = {})
      : world(domain, std::move(spec)),
        dm(domain, task, world, sink, WorldState{}, std::move(options)) {}
  SimRun(sim::WorldSpec spec, TaskStructure t)
      : task(std::move(t)),
        world(domain, std::move(spec)),
        dm(domain, task, world, sink, WorldState{}) {}

  // The human assistant's report as in the paper, in his order, then a customer's order.
  void paper_report_and_order(const std::string& item) {
    for (const auto& [i, l] : std::vector<std::pair<std::string, std::string>>{
             {"soda", "shelf1"}, {"beer", "shelf1"}, {"soup", "shelf2"}, {"biscuits", "shelf3"}})
      world.hear(Term("report", {Term(i), Term(l)}));
    world.hear(Term("request", {Term(item)}), "order-1");
  }

  std::string dump() const { return testing::dump(sink, dm); }
};

// A dialogue manager on any shipped domain's task against a simulated world: the robot starts
// with what the world file says it knows (its report and its known facts), as the server does.
struct DomainRun {
  Domain domain;
  TaskStructure task;
  sim::WorldSpec spec;
  sim::SimWorld world;
  RecordingSink sink;
  DialogueManager dm;

  static TaskStructure load_task(const std::string& path) {
    auto t = load_task_file(source_path(path));
    if (!t) throw std::runtime_error(t.error().str());
    return std::move(t).value();
  }
  static WorldState initial(const sim::WorldSpec& w) {
    WorldState s;
    s.report = w.report;
    s.facts = w.known;
    return s;
  }
  DomainRun(const std::string& domain_name, const std::string& task_path,
            const std::string& world_file)
      : domain(shipped_domain(domain_name)),
        task(load_task(task_path)),
        spec(shipped_world(world_file, domain)),
        world(domain, spec),
        dm(domain, task, world, sink, initial(spec)) {}
  std::string dump() const { return testing::dump(sink, dm); }
};

inline std::vector<std::string> situations(const RecordingSink& sink) {
  std::vector<std::string> out;
  for (const auto& s : sink.all<SituationEvent>()) out.push_back(s.task + "/" + s.situation);
  return out;
}
inline std::vector<std::string> emotions(const RecordingSink& sink) {
  std::vector<std::string> out;
  for (const auto& e : sink.all<EmotionChange>()) out.push_back(to_string(e.to));
  return out;
}
inline std::vector<std::string> actions(const DiagnosisResult& d) {
  std::vector<std::string> out;
  for (const auto& a : d.best.actions) out.push_back(a.action.str());
  return out;
}
inline std::vector<std::string> goals(const DecisionResult& d) {
  std::vector<std::string> out;
  for (const auto& g : d.chosen) out.push_back(g.action.str());
  return out;
}
inline std::vector<std::string> labels(const Plan& p) {
  std::vector<std::string> out;
  for (const auto& s : p.steps) out.push_back(s.label);
  return out;
}

}  // namespace situate::testing
