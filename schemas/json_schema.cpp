#include "schemas/json_schema.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "schemas/json_io.hpp"

// valijson is not written for our warning flags; its headers are not ours to fix.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
#pragma GCC diagnostic ignored "-Woverloaded-virtual"
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>
#pragma GCC diagnostic pop

namespace situate {

using nlohmann::json;

struct JsonSchema::Compiled {
  json doc;  // kept for turning valijson's terse messages into plain words
  valijson::Schema schema;
};

namespace {

// GCC, after inlining nlohmann's accessors into the pointer walks below, warns that the
// library's internal object pointer might be null (a known false positive of -O2 path
// analysis); the walks themselves check every pointer they follow.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"

// An array index token, or npos when `tok` is not one.
std::size_t to_index(const std::string& tok) {
  if (tok.empty() || tok.size() > 18 ||
      !std::all_of(tok.begin(), tok.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::string::npos;
  }
  return std::stoul(tok);
}

// Follows local "$ref"s ("#/definitions/x"); siblings of a $ref are ignored, as in draft-07.
const json* resolve(const json& root, const json* node) {
  for (int hops = 0; node != nullptr && node->is_object() && hops < 16; ++hops) {
    const std::string target = node->value("$ref", "");
    if (target.empty()) return node;
    if (target[0] != '#') return nullptr;
    try {
      node = &root.at(json::json_pointer(target.substr(1)));
    } catch (const json::exception&) {
      return nullptr;
    }
  }
  return node;
}

// The schema node that governs the value at `tokens` (walking the document alongside to know
// which tokens are array indexes), or null when the schema does not say (e.g. under oneOf).
const json* schema_for(const json& schema, const json& doc,
                       const std::vector<std::string>& tokens) {
  const json* s = resolve(schema, &schema);
  const json* d = &doc;
  for (const auto& tok : tokens) {
    if (s == nullptr || d == nullptr || !s->is_object()) return nullptr;
    const json* next = nullptr;
    if (d->is_array()) {
      if (const auto it = s->find("items"); it != s->end() && it->is_object()) next = &*it;
      const std::size_t i = to_index(tok);
      d = i < d->size() ? &(*d)[i] : nullptr;
    } else if (d->is_object()) {
      const auto props = s->find("properties");
      if (props != s->end() && props->contains(tok)) {
        next = &(*props)[tok];
      } else if (const auto ap = s->find("additionalProperties");
                 ap != s->end() && ap->is_object()) {
        next = &*ap;
      }
      const auto di = d->find(tok);
      d = di != d->end() ? &*di : nullptr;
    } else {
      return nullptr;
    }
    s = resolve(schema, next);
  }
  return s;
}

std::string with_article(const std::string& type) {
  if (type == "object" || type == "array" || type == "integer") return "an " + type;
  if (type == "boolean") return "true or false";
  if (type == "null") return "null";
  return "a " + type;
}

std::string expected_types(const json& t) {
  if (t.is_string()) return with_article(t.get<std::string>());
  std::string out;
  if (t.is_array()) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i) out += i + 1 == t.size() ? " or " : ", ";
      out += with_article(t[i].get<std::string>());
    }
  }
  return out;
}

std::string found(const json& v) {
  if (v.is_string()) return "a string";
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  return v.dump();  // numbers, booleans and null read best as themselves
}

std::string lower_first(std::string s) {
  if (!s.empty() && s[0] >= 'A' && s[0] <= 'Z') s[0] = static_cast<char>(s[0] - 'A' + 'a');
  while (!s.empty() && (s.back() == '.' || s.back() == ' ')) s.pop_back();
  return s;
}

bool starts_with(const std::string& s, std::string_view prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The text between `open` and the last `close` of a valijson message, e.g. a property name.
std::string quoted_in(const std::string& msg, std::string_view open) {
  const auto b = msg.find(open);
  const auto e = msg.rfind('\'');
  if (b == std::string::npos || e == std::string::npos || e < b + open.size()) return "";
  return msg.substr(b + open.size(), e - b - open.size());
}

// One valijson error, placed: its pointer tokens and the value they reach.
struct Fault {
  std::vector<std::string> tokens;
  const json* value = nullptr;
  std::string description;
  bool generic = false;          // "failed to validate item #3": only says a child failed
  bool alternatives = false;     // a oneOf / anyOf failure
  std::string unknown_property;  // set when the fault is a property the schema does not allow
};

Fault place(const valijson::ValidationResults::Error& e, const json& doc) {
  Fault f;
  f.description = e.description;
  const json* d = &doc;
  for (std::size_t i = 1; i < e.context.size(); ++i) {  // [0] is "<root>"
    std::string tok = e.context[i];
    if (tok.size() >= 2 && tok.front() == '[' && tok.back() == ']')
      tok = tok.substr(1, tok.size() - 2);
    if (d != nullptr && d->is_array()) {
      const std::size_t idx = to_index(tok);
      d = idx < d->size() ? &(*d)[idx] : nullptr;
    } else if (d != nullptr && d->is_object()) {
      const auto it = d->find(tok);
      d = it != d->end() ? &*it : nullptr;
    } else {
      d = nullptr;
    }
    f.tokens.push_back(std::move(tok));
  }
  // An unknown property is reported on its object; point at the property itself.
  if (starts_with(e.description, "Object contains a property that could not be validated")) {
    f.unknown_property = quoted_in(e.description, "constraints: '");
    const json* parent = d;
    d = nullptr;
    if (parent != nullptr && parent->is_object()) {
      if (const auto it = parent->find(f.unknown_property); it != parent->end()) d = &*it;
    }
    f.tokens.push_back(f.unknown_property);
  }
  f.value = d;
  f.generic = starts_with(e.description, "Failed to validate") ||
              starts_with(e.description, "Cannot validate");
  f.alternatives = e.description.find("oneOf") != std::string::npos ||
                   e.description.find("anyOf") != std::string::npos ||
                   e.description.find("exactly one child schema") != std::string::npos;
  return f;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ", ";
    out += names[i];
  }
  return out;
}

// Why a value fits none of a oneOf's forms.
std::string explain_alternatives(const json* node, const json* value) {
  // oneOf of {"required": [x]} branches: "exactly one of x, y, z".
  const auto one_key_each = [](const json& branches) {
    return std::all_of(branches.begin(), branches.end(), [](const json& b) {
      return b.is_object() && b.size() == 1 && b.contains("required") && b["required"].size() == 1;
    });
  };
  if (node != nullptr && node->contains("oneOf") && one_key_each((*node)["oneOf"])) {
    std::vector<std::string> names;
    std::vector<std::string> present;
    for (const auto& branch : (*node)["oneOf"]) {
      const auto name = branch["required"][0].get<std::string>();
      names.push_back(name);
      if (value != nullptr && value->is_object() && value->contains(name)) present.push_back(name);
    }
    return "needs exactly one of " + join_names(names) + " (found " +
           (present.empty() ? std::string("none") : join_names(present)) + ")";
  }
  // Otherwise the schema's own words for its forms, when it has them.
  if (node != nullptr && node->contains("description") && (*node)["description"].is_string())
    return "does not match any of the allowed forms: " + (*node)["description"].get<std::string>();
  return "does not match any of the allowed forms";
}

// valijson's message in plain words, using the schema for what it expected.
std::string explain(const Fault& f, const json& schema, const json& doc) {
  const std::string& msg = f.description;
  if (!f.unknown_property.empty()) {
    const std::vector<std::string> parent(f.tokens.begin(), f.tokens.end() - 1);
    const json* node = schema_for(schema, doc, parent);
    std::vector<std::string> allowed;
    if (node != nullptr && node->contains("properties")) {
      for (const auto& [k, unused] : (*node)["properties"].items()) allowed.push_back(k);
    }
    return "unknown property '" + f.unknown_property + "'" +
           (allowed.empty() ? std::string() : " (allowed: " + join_names(allowed) + ")");
  }
  const json* node = schema_for(schema, doc, f.tokens);
  const json* v = f.value;
  auto num = [&](const char* key) {
    return node != nullptr && node->contains(key) ? (*node)[key].dump() : "";
  };

  if (starts_with(msg, "Missing required property")) {
    return "missing required property '" + quoted_in(msg, "property '") + "'";
  }
  if (f.alternatives) return explain_alternatives(node, v);
  if (v != nullptr && starts_with(msg, "Value type not permitted")) {
    if (node != nullptr && node->contains("type")) {
      return "expected " + expected_types((*node)["type"]) + ", found " + found(*v);
    }
    return "wrong type: found " + found(*v);
  }
  if (v != nullptr && starts_with(msg, "Expected number greater than") && !num("minimum").empty()) {
    return "must be at least " + num("minimum") + ", found " + v->dump();
  }
  if (v != nullptr && starts_with(msg, "Expected number less than") && !num("maximum").empty()) {
    return "must be at most " + num("maximum") + ", found " + v->dump();
  }
  if (starts_with(msg, "Array should contain no fewer than") && !num("minItems").empty()) {
    return "needs at least " + num("minItems") + (num("minItems") == "1" ? " entry" : " entries");
  }
  if (starts_with(msg, "Array should contain no more than") && !num("maxItems").empty()) {
    return "may have at most " + num("maxItems") + " entries";
  }
  if (starts_with(msg, "String should be no fewer than") && num("minLength") == "1") {
    return "must not be empty";
  }
  if (v != nullptr && starts_with(msg, "Failed to match regex") && node != nullptr) {
    if (!v->is_string()) return lower_first(msg);
    const std::string why = node->value("description", "");
    return "'" + v->get<std::string>() + "' is not allowed here" +
           (why.empty() ? "" : ": " + lower_first(why));
  }
  if (v != nullptr && starts_with(msg, "Failed to match against any enum values") &&
      node != nullptr && node->contains("enum") && (*node)["enum"].is_array()) {
    const json& e = (*node)["enum"];
    std::string allowed;
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (i) allowed += i + 1 == e.size() ? " or " : ", ";
      allowed += dump_text(e[i]);
    }
    return "must be " + allowed + ", found " + (v->is_string() ? dump_text(*v) : found(*v));
  }
  if (starts_with(msg, "Failed to match expected value set by 'const'") && !num("const").empty()) {
    return "must be " + num("const");
  }
  return lower_first(msg);
}

#pragma GCC diagnostic pop

}  // namespace

JsonSchema::JsonSchema(json schema) : c_(std::make_unique<Compiled>()) {
  c_->doc = std::move(schema);
  try {
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    const valijson::adapters::NlohmannJsonAdapter adapter(c_->doc);
    parser.populateSchema(adapter, c_->schema);
  } catch (const std::exception& e) {
    throw std::logic_error(std::string("JSON Schema does not load: ") + e.what());
  }
}

JsonSchema::~JsonSchema() = default;
JsonSchema::JsonSchema(JsonSchema&&) noexcept = default;
JsonSchema& JsonSchema::operator=(JsonSchema&&) noexcept = default;

std::optional<Error> JsonSchema::check(const json& doc, const std::string& source) const {
  const Compiled& c = *c_;
  // A Validator caches regexes, so each call has its own; the Schema is shared read-only.
  valijson::Validator validator;
  valijson::ValidationResults results;
  const valijson::adapters::NlohmannJsonAdapter target(doc);
  if (validator.validate(c.schema, target, &results)) return std::nullopt;

  // valijson reports the leaf fault and then every enclosing one; the deepest is the useful
  // one. Among equally deep ones, a failed oneOf explains its branches' faults, and a specific
  // message beats "a child failed".
  std::vector<Fault> faults;
  for (const auto& e : results) faults.push_back(place(e, doc));
  if (faults.empty()) return Error{source, "", "does not conform to the schema"};
  auto rank = [](const Fault& f) {
    return std::make_pair(f.tokens.size(), f.alternatives ? 2 : f.generic ? 0 : 1);
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < faults.size(); ++i) {
    if (rank(faults[i]) > rank(faults[best])) best = i;
  }
  const Fault& f = faults[best];
  std::string message = explain(f, c.doc, doc);
  // A fault inside one of several allowed forms may be allowed in another ('placed' is unknown
  // to a single placement): say which forms there are.
  for (const Fault& a : faults) {
    if (a.alternatives && a.tokens.size() < f.tokens.size() &&
        std::equal(a.tokens.begin(), a.tokens.end(), f.tokens.begin())) {
      message += " (" + explain(a, c.doc, doc) + ")";
      break;
    }
  }
  std::string pointer;
  for (const auto& tok : f.tokens) pointer = pointer_join(pointer, tok);
  return Error{source, pointer, message};
}

std::optional<Error> validate(const json& doc, const char* schema_text, const std::string& source) {
  static std::mutex mu;
  static std::map<const char*, std::unique_ptr<JsonSchema>> cache;
  const JsonSchema* schema = nullptr;
  {
    const std::lock_guard<std::mutex> lock(mu);
    auto& slot = cache[schema_text];
    // A broken embedded schema is a bug in the build, not bad input: JsonSchema throws.
    if (!slot) slot = std::make_unique<JsonSchema>(json::parse(schema_text));
    schema = slot.get();
  }
  return schema->check(doc, source);
}

}  // namespace situate
