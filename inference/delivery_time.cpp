#include "inference/delivery_time.hpp"

#include <algorithm>

namespace situate {

namespace {

bool names_handover(const Domain& domain, const Term& step) {
  return std::any_of(step.args.begin(), step.args.end(),
                     [&](const Term& a) { return domain.is_handover(a.str()); });
}

const GoalActionSchema* delivery(const Domain& domain) {
  for (const auto& g : domain.planning.goal_actions)
    if (std::any_of(g.steps.begin(), g.steps.end(),
                    [&](const Term& s) { return names_handover(domain, s); }))
      return &g;
  return nullptr;
}

}  // namespace

std::optional<double> delivery_time(const Domain& domain, const std::string& item,
                                    const std::string& from) {
  if (domain.robot.handover.empty()) return std::nullopt;
  const GoalActionSchema* g = delivery(domain);
  if (!g) return std::nullopt;
  Bindings b;
  for (const auto& p : g->params) b.bind(p, Term(p == g->object ? item : from));
  std::string at = domain.robot.handover.front();
  for (const auto& step : g->steps)
    if (names_handover(domain, step)) {
      for (const auto& a : step.args)
        if (domain.is_handover(a.str())) at = a.str();
      break;
    }
  double time = 0.0;
  for (const auto& step : g->steps) {
    const Term s = substitute(step, b);
    const PrimitiveSchema* prim = domain.primitive(s.functor);
    if (!prim) continue;
    Bindings pb;
    for (std::size_t k = 0; k < prim->params.size() && k < s.args.size(); ++k)
      pb.bind(prim->params[k], s.args[k]);
    time += value_of(domain, prim->time, pb);
    if (prim->moves_robot_to) {
      if (const Term* to = pb.find(*prim->moves_robot_to)) {
        time += domain.travel(at, to->str()) * domain.planning.time_per_distance;
        at = to->str();
      }
    }
  }
  return time;
}

}  // namespace situate
