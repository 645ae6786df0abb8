// Domain files to Domain: the schema first, then the reader (schemas/domain_reader.hpp), whose
// core is here: the order it reads the sections in, terms, ids and references.
#include "schemas/domain_io.hpp"

#include "schemas/domain_reader.hpp"
#include "schemas/json_io.hpp"
#include "schemas/json_schema.hpp"

namespace situate {
namespace domain_reading {

std::string known_names(const Index& index) {
  constexpr std::size_t kShown = 12;
  std::string out;
  std::size_t n = 0;
  for (const auto& [name, unused] : index) {
    if (n == kShown) return out + ", ...";
    if (n++) out += ", ";
    out += name;
  }
  return out;
}

Domain DomainReader::read(const json& j) {
  Domain d;
  d.name = j.at("name").get<std::string>();
  d.description = j.value("description", "");
  read_locations(j.at("locations"), d);
  if (j.contains("travel_costs")) read_travel_costs(j["travel_costs"], d);
  if (j.contains("categories")) read_categories(j["categories"], d);
  if (j.contains("items")) read_items(j["items"], d);
  read_catalogue(j, d);
  read_robot(j.at("robot"), d);
  d.facts = terms(j, "facts", Ptr{}, Use::kFact);
  read_skills(j, d);
  read_perceivable(j, d);
  read_failure_kinds(j, d);
  read_phrases(j, d);
  read_diagnosis(j.at("diagnosis"), d.diagnosis);
  read_decision(j.at("decision"), d.decision);
  read_planning(j.at("planning"), d);
  // These need the goal actions and primitives, read after the decision section.
  check_decision_goals(d.decision, d.planning);
  check_success_attributes(d);
  return d;
}

void DomainReader::fail(const Ptr& p, std::string message) const {
  throw Fault{Error{source_, p.s, std::move(message)}};
}

Term DomainReader::term(const json& j, const Ptr& p, Use use) const {
  auto t = parse_term_at(j.get<std::string>(), source_, p.s);
  if (!t) throw Fault{t.error()};
  if (use == Use::kFact && !t->is_ground()) {
    fail(p, "a fact must be ground (no variables): '" + t->str() + "'");
  }
  if (use == Use::kPattern && t->is_variable()) {
    fail(p, "a bare variable '" + t->str() + "' is not allowed here; write a term such as on(I,N)");
  }
  return std::move(t).value();
}

// The terms under `key` of `obj`, or none when the key is absent.
std::vector<Term> DomainReader::terms(const json& obj, const char* key, const Ptr& p,
                                      Use use) const {
  std::vector<Term> out;
  if (!obj.contains(key)) return out;
  const json& list = obj[key];
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(term(list[i], p / key / i, use));
  return out;
}

// Registers entry `i` of `list` under `id` (its field `field`); ids are unique per kind.
void DomainReader::add_id(Index& index, const std::string& id, std::size_t i, const Ptr& list,
                          const char* kind, const char* field) const {
  const auto [it, fresh] = index.emplace(id, i);
  if (!fresh) {
    fail(list / i / field, std::string("duplicate ") + kind + " '" + id + "' (first at " +
                               (list / it->second).s + ")");
  }
}

void DomainReader::require_known(const Index& index, const std::string& name, const Ptr& p,
                                 const char* kind) const {
  if (index.find(name) == index.end()) {
    fail(p, std::string("unknown ") + kind + " '" + name + "' (known: " + known_names(index) + ")");
  }
}

}  // namespace domain_reading

Result<Domain> parse_domain(const nlohmann::json& j, const std::string& source) {
  if (auto e = validate(j, schemas::domain_schema_json, source)) return *e;
  try {
    return domain_reading::DomainReader(source).read(j);
  } catch (const domain_reading::Fault& f) {
    return f.error;
  } catch (const nlohmann::json::exception& e) {
    // The schema admitted something the reader did not expect: a bug, but still a value.
    return Error{source, "", std::string("cannot read the domain: ") + e.what()};
  }
}

Result<Domain> load_domain_file(const std::string& path) {
  auto j = read_json_file(path);
  if (!j) return j.error();
  return parse_domain(*j, path);
}

}  // namespace situate
