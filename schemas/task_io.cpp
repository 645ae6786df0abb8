#include "schemas/task_io.hpp"

#include <utility>

#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"

namespace situate {
namespace {

using nlohmann::json;

// As in domain_io.cpp: the first fault ends the reading; caught in parse_task_structure.
struct Fault {
  Error error;
};

class TaskReader {
 public:
  explicit TaskReader(const std::string& source) : source_(source) {}

  TaskStructure read(const json& j) {
    TaskStructure t;
    t.name = j.at("name").get<std::string>();
    t.description = j.value("description", "");
    t.main = j.at("main").get<std::string>();
    t.max_cycles = j.value("max_cycles", t.max_cycles);
    t.max_depth = j.value("max_depth", t.max_depth);
    if (j.contains("recovery")) {
      const json& list = j["recovery"];
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string p = pointer_join("/recovery", i);
        RecoveryProtocol r;
        r.on = FailureKind(
            list[i].at("on").get<std::string>());  // declared: checked against the domain
        r.retries = list[i].value("retries", 1);
        r.actions = terms(list[i], "do", p);
        r.task = list[i].value("task", "");
        t.recovery.push_back(std::move(r));
      }
    }
    const json& tasks = j.at("tasks");
    for (std::size_t i = 0; i < tasks.size(); ++i)
      t.tasks.push_back(task(tasks[i], pointer_join("/tasks", i)));
    return t;
  }

 private:
  Term term(const json& j, const std::string& pointer) const {
    auto t = parse_term_at(j.get<std::string>(), source_, pointer);
    if (!t) throw Fault{t.error()};
    return std::move(t).value();
  }

  std::vector<Term> terms(const json& parent, const char* key, const std::string& base) const {
    std::vector<Term> out;
    if (!parent.contains(key)) return out;
    const json& list = parent[key];
    const std::string p = pointer_join(base, key);
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(term(list[i], pointer_join(p, i)));
    return out;
  }

  static std::vector<std::string> names(const json& parent, const char* key) {
    if (!parent.contains(key)) return {};
    return parent[key].get<std::vector<std::string>>();
  }

  TaskDef task(const json& j, const std::string& p) const {
    TaskDef t;
    t.id = j.at("id").get<std::string>();
    t.in = names(j, "in");
    t.out = names(j, "out");
    t.locals = names(j, "locals");
    t.initial = j.at("initial").get<std::string>();
    const json& list = j.at("situations");
    for (std::size_t i = 0; i < list.size(); ++i)
      t.situations.push_back(situation(list[i], pointer_join(pointer_join(p, "situations"), i)));
    return t;
  }

  Situation situation(const json& j, const std::string& p) const {
    Situation s;
    s.id = j.at("id").get<std::string>();
    s.kind = *parse_situation_kind(j.at("kind").get<std::string>());  // the schema's enum
    if (j.contains("do")) s.command = term(j["do"], pointer_join(p, "do"));
    s.task = j.value("task", "");
    s.in = terms(j, "in", p);
    s.out = names(j, "out");
    if (j.contains("result")) s.result = term(j["result"], pointer_join(p, "result"));
    s.goals = terms(j, "goals", p);
    s.goals_for = terms(j, "for", p);
    if (s.kind == SituationKind::kEmbedded && s.task.empty())
      throw Fault{Error{source_, p, "an embedded situation names its sub-task (task)"}};
    if (j.contains("arcs")) {
      const json& arcs = j["arcs"];
      for (std::size_t i = 0; i < arcs.size(); ++i)
        s.arcs.push_back(arc(arcs[i], pointer_join(pointer_join(p, "arcs"), i)));
    }
    return s;
  }

  Arc arc(const json& j, const std::string& p) const {
    Arc a;
    a.expectation.pattern = term(j.at("expect"), pointer_join(p, "expect"));
    a.expectation.when = terms(j, "when", p);
    if (j.contains("emotion")) {
      EmotiveValue v;
      v.emotion = *parse_emotion(j["emotion"].get<std::string>());  // the schema's enum
      v.intensity = j.value("intensity", v.emotion == Emotion::kNeutral ? 0.0 : 0.7);
      a.expectation.emotive = v;
    } else if (j.contains("intensity")) {
      throw Fault{Error{source_, pointer_join(p, "intensity"), "an intensity needs an emotion"}};
    }
    a.actions = terms(j, "do", p);
    a.next = j.at("next").get<std::string>();
    a.order = j.value("order", "");
    return a;
  }

  const std::string& source_;
};

}  // namespace

Result<TaskStructure> parse_task_structure(const nlohmann::json& j, const std::string& source) {
  if (auto e = validate(j, schemas::task_schema_json, source)) return *e;
  try {
    TaskStructure t = TaskReader(source).read(j);
    if (auto e = check_task_structure(t, source)) return *e;
    return t;
  } catch (const Fault& f) {
    return f.error;
  } catch (const nlohmann::json::exception& e) {
    return Error{source, "", std::string("cannot read the task structure: ") + e.what()};
  }
}

Result<TaskStructure> load_task_file(const std::string& path) {
  auto j = read_json_file(path);
  if (!j) return j.error();
  return parse_task_structure(*j, path);
}

}  // namespace situate
