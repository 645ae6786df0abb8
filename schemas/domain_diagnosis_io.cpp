// The domain's diagnosis section: the agent, its visit and contexts, the rules and the
// scoring features (the paper's heuristics).
#include "schemas/domain_reader.hpp"

namespace situate::domain_reading {

void DomainReader::read_diagnosis(const json& j, DiagnosisSpec& s) {
  const Ptr p{"/diagnosis"};
  s.agent = j.at("agent").get<std::string>();
  if (j.contains("visit")) s.visit = term(j["visit"], p / "visit");
  if (j.contains("contexts")) {
    const json& list = j["contexts"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      auto c = list[i].get<std::string>();
      require_known(locations_, c, p / "contexts" / i, "location");
      if (contains(s.contexts, c)) fail(p / "contexts" / i, "context '" + c + "' is listed twice");
      s.contexts.push_back(std::move(c));
    }
  }
  if (s.visit && s.contexts.empty()) {
    fail(p / "visit", "a visit needs the contexts the agent goes to (diagnosis.contexts)");
  }
  if (j.contains("origin")) {
    s.origin = j["origin"].get<std::string>();
    require_known(locations_, *s.origin, p / "origin", "location");
  }
  if (j.contains("observes")) s.observes = term(j["observes"], p / "observes");

  const json& rules = j.at("rules");
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const json& r = rules[i];
    const Ptr rp = p / "rules" / i;
    DiagnosisRule rule;
    rule.action = term(r.at("action"), rp / "action");
    rule.produces = terms(r, "produces", rp);
    rule.requires_ = terms(r, "requires", rp);
    rule.unless = terms(r, "unless", rp);
    rule.supported_by = terms(r, "supported_by", rp);
    rule.prior = r.value("prior", 0.0);
    s.rules.push_back(std::move(rule));
  }

  const json& features = j.at("heuristics");  // the paper's word for the scoring features
  for (std::size_t i = 0; i < features.size(); ++i) {
    const json& f = features[i];
    const Ptr fp = p / "heuristics" / i;
    ScoringFeature feature;
    feature.name = f.at("name").get<std::string>();
    feature.weight = f.at("weight").get<double>();
    // The schema lets exactly one of these through.
    if (f.contains("count")) {
      feature.kind = ScoringFeature::Kind::kCount;
      feature.patterns = terms(f, "count", fp, Use::kAny);
    } else if (f.contains("distribution")) {
      feature.kind = ScoringFeature::Kind::kDistribution;
      feature.patterns.push_back(term(f["distribution"], fp / "distribution", Use::kAny));
    } else if (f.contains("prior")) {
      feature.kind = ScoringFeature::Kind::kPrior;
    } else {
      feature.kind = ScoringFeature::Kind::kSupport;
    }
    s.scoring.push_back(std::move(feature));
  }
  if (j.contains("max_tree_nodes")) s.max_tree_nodes = j["max_tree_nodes"].get<std::size_t>();
}

}  // namespace situate::domain_reading
