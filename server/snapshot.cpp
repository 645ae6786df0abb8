#include "server/snapshot.hpp"

#include <utility>

#include "inference/stock.hpp"
#include "schemas/state_io.hpp"

namespace situate::server {

using nlohmann::json;

json where_to_json(const WhereReport& w) {
  return {{"status", to_string(w.status)},
          {"mode", w.mode},
          {"task", w.task},
          {"situation", w.situation},
          {"kind", to_string(w.kind)},
          {"stack", w.stack},
          {"reason", w.reason},
          {"cycle", w.cycle},
          {"plan_step", w.plan_step},
          {"plan", w.plan}};
}

namespace {

// A simulator's true facts as the world view shows them: those that are not the domain's own
// static ones (the static ones it no longer holds are missing from `facts`).
json true_facts(const FactBase& static_facts, const std::vector<Term>& facts) {
  json out = json::array();
  for (const auto& f : facts)
    if (!static_facts.contains(f)) out.push_back(f.str());
  return out;
}

json help_to_json(const std::optional<HelpRequest>& h) {
  if (!h) return nullptr;
  return {{"request_id", h->id},
          {"task", h->task},
          {"situation", h->situation},
          {"question", h->question.str()},
          {"reason", h->reason}};
}

// GET /api/v1/world: what the robot believes beside what is true, when the robot tells it.
json world_view(const FactBase& static_facts, const WorldState& st, json& state,
                const std::string& world, const RobotTruth& truth) {
  json w = {{"believed", state["beliefs"]}, {"observed", state["observations"]}, {"world", world}};
  json believed_facts = json::array();
  for (const auto& f : st.facts) believed_facts.push_back(f.str());
  w["believed_facts"] = std::move(believed_facts);
  w["true"] = truth.contents ? *truth.contents : json(nullptr);
  if (truth.contents && truth.facts) w["true_facts"] = true_facts(static_facts, *truth.facts);
  if (truth.contents && truth.handed_over) w["handed_over"] = *truth.handed_over;
  w["robot_at"] = st.robot_at;
  w["holding"] = state["robot"]["holding"];
  return w;
}

}  // namespace

Snapshot take_snapshot(const Domain& domain, const FactBase& static_facts,
                       const DialogueManager* dm, const RobotView& robot, const RobotTruth& truth) {
  Snapshot out;
  json& s = out.state;
  if (dm) {
    const WorldState& st = dm->state();
    s = state_to_json(st);
    if (!s.contains("beliefs")) s["beliefs"] = s["report"];  // none of its own: the report
    const WhereReport wr = dm->where();
    out.where = where_to_json(wr);
    out.status = robot.broken ? "error" : to_string(dm->status());
    s["status"] = out.status;
    s["situation"] = out.where;
    s["emotion"] = {{"emotion", to_string(wr.emotion)}, {"intensity", wr.intensity}};
    s["help"] = help_to_json(dm->pending_help());
    s["steps"] = dm->steps();
    s["cycles"] = dm->total_cycles();
    s["error"] = dm->error();
    s["robot"]["name"] = robot.name;
    s["robot"]["kind"] = robot.kind;
    s["robot"]["link"] = robot.link.empty() ? "in_process" : robot.link;
    s["robot"]["reactive"] = robot.reactive;
    s["world"] = robot.world;
    out.world = world_view(static_facts, st, s, robot.world, truth);

    out.units = units_in_stock(domain, st);
    for (const auto& p : believed(st))
      if (!domain.is_handover(p.location)) out.places.emplace(product_of(p.item), p.location);
    for (const auto& [arm, item] : st.holding)
      out.places.emplace(product_of(item), domain.robot.home);
    const InputEvent& o = dm->current_order();
    if (const auto id = o.order_id.number(); id && !o.content.args.empty())
      out.serving = OrderQueue::Order{*id, o.content.args[0].str()};
  }
  s["emergency_stop"] = robot.emergency_stop;
  return out;
}

}  // namespace situate::server
