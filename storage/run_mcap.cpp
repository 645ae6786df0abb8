#include "storage/run_mcap.hpp"

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <map>
#include <vector>

#include "schemas/json_io.hpp"
#include "storage/mcap_writer.hpp"

namespace situate {

using nlohmann::json;

namespace {

// ---- The channels' JSON Schemas: what the store writes (storage/event_json.cpp,
// to_json of each repository: storage/run_repository.cpp, event_log.cpp,
// order_repository.cpp, help_repository.cpp). Open (a later field does not make an old schema
// wrong), and in the subset Foxglove reads (its mcap-support parseJsonSchema): every property has
// one type of boolean, string, number, integer, object or array; an object lists its properties
// (maybe none), an array its items' type; no null (a null field is left out of the message).

json of_type(const char* type) {
  return {{"type", type}};
}

json array_of(json items) {
  return {{"type", "array"}, {"items", std::move(items)}};
}

// An object whose properties are all required; `title` and `description` may be null.
json object(const char* title, const char* description, json properties) {
  std::vector<std::string> required;
  for (const auto& [name, _] : properties.items()) required.push_back(name);
  json j = {{"type", "object"}, {"properties", std::move(properties)}, {"required", required}};
  if (title) j["title"] = title;
  if (description) j["description"] = description;
  return j;
}

// An object the schema does not describe further (trees, scores, an unknown payload).
json open_object(const char* description) {
  return {{"type", "object"}, {"properties", json::object()}, {"description", description}};
}

// Milliseconds since the Unix epoch: a number, since Foxglove takes an integer for 32 bits.
json millis() {
  return {{"type", "number"}, {"description", "milliseconds since the Unix epoch"}};
}

json optional(json schema, std::initializer_list<const char*> names) {
  for (const char* n : names)
    schema["required"].erase(std::find(schema["required"].begin(), schema["required"].end(), n));
  return schema;
}

json payload_schema(const std::string& type) {
  const json s = of_type("string");
  if (type == "situation")
    return object(
        nullptr, "a situation the dialogue manager entered",
        {{"task", s}, {"situation", s}, {"kind", s}, {"depth", of_type("integer")}, {"reason", s}});
  if (type == "emotion")
    return object(nullptr, "a change of the face",
                  {{"from", s},
                   {"to", s},
                   {"intensity", of_type("number")},
                   {"reason", s},
                   {"gesture", array_of(of_type("number"))}});
  if (type == "cycle")
    return object(nullptr, "an inference cycle, summed up (the trees are on /situate/cycles)",
                  {{"number", of_type("integer")},
                   {"task", s},
                   {"situation", s},
                   {"trigger", s},
                   {"ok", of_type("boolean")},
                   {"diagnosis", array_of(s)},
                   {"decision", array_of(s)},
                   {"plan", array_of(s)},
                   {"microseconds", of_type("number")}});
  if (type == "order")
    return object(nullptr, "a change of an order's status",
                  {{"order_id", s}, {"content", s}, {"status", s}, {"reason", s}});
  if (type == "help")
    return optional(object(nullptr, "a help request raised, answered or expired",
                           {{"request_id", of_type("integer")},
                            {"task", s},
                            {"situation", s},
                            {"question", s},
                            {"reason", s},
                            {"answered", of_type("boolean")},
                            {"answer", s}}),
                    {"answer"});
  if (type == "robot")
    return object(nullptr,
                  "a command given to the robot and its outcome (failure none: it succeeded); "
                  "also the link's and the reactive systems' changes (commands link, reactive)",
                  {{"command", s}, {"failure", s}, {"detail", s}});
  return open_object("an event of a type this version does not know");
}

json event_schema(const std::string& type) {
  const std::string title = "situate.events." + type;
  return object(title.c_str(), "one event of a run's log",
                {{"id", of_type("integer")},
                 {"run_id", of_type("integer")},
                 {"time_ms", millis()},
                 {"type", {{"type", "string"}, {"const", type}}},
                 {"payload", payload_schema(type)}});
}

json cycle_schema() {
  const json s = of_type("string");
  return optional(
      object(
          "situate.cycle", "one daily-life inference cycle with its trees",
          {{"id", of_type("integer")},
           {"run_id", of_type("integer")},
           {"number", of_type("integer")},
           {"started_ms", millis()},
           {"task", s},
           {"situation", s},
           {"trigger", s},
           {"outcome", s},
           {"ok", of_type("boolean")},
           {"observation", open_object("what was observed")},
           {"chosen",
            object(nullptr, "the chosen paths",
                   {{"diagnosis", array_of(s)}, {"decision", array_of(s)}, {"plan", array_of(s)}})},
           {"scores", open_object("as GET /api/v1/cycles/{id} gives them")},
           {"timings", open_object("per stage: nodes expanded, microseconds")},
           {"emotions",
            array_of(object(nullptr, "an emotion the cycle raised",
                            {{"emotion", s}, {"intensity", of_type("number")}, {"reason", s}}))},
           {"trees", open_object("the diagnosis, decision and planning trees")}}),
      {"trees"});
}

json order_schema() {
  const json s = of_type("string");
  return object("situate.order", "an order as it ended (or stands)",
                {{"id", of_type("integer")},
                 {"run_id", of_type("integer")},
                 {"item", s},
                 {"status", s},
                 {"reason", s},
                 {"created_ms", millis()},
                 {"updated_ms", millis()},
                 {"client_role", s},
                 {"client", s}});
}

json help_schema() {
  const json s = of_type("string");
  return optional(object("situate.help_request", "a help request and its answer",
                         {{"id", of_type("integer")},
                          {"run_id", of_type("integer")},
                          {"request_id", of_type("integer")},
                          {"task", s},
                          {"situation", s},
                          {"question", s},
                          {"reason", s},
                          {"status", s},
                          {"answer", s},
                          {"created_ms", millis()},
                          {"answered_ms", millis()}}),
                  {"answer", "answered_ms"});
}

std::uint64_t nanoseconds(const json& record, const char* key) {
  const auto ms = record.is_object() ? record.value(key, std::int64_t{0}) : 0;
  return static_cast<std::uint64_t>(std::max<std::int64_t>(ms, 0)) * 1'000'000u;
}

std::string text_of(const json& v) {
  return v.is_string() ? v.get<std::string>() : dump_text(v);
}

}  // namespace

std::string run_to_mcap(const json& exported, const std::string& library) {
  mcap::Writer w({.profile = "", .library = library});
  const json& run = exported.at("run");
  mcap::KeyValues meta;
  for (const auto& [k, v] : run.items()) meta.emplace_back(k, text_of(v));
  meta.emplace_back("format", text_of(exported.value("format", json("situate-run"))));
  if (exported.contains("schema_version"))
    meta.emplace_back("schema_version", text_of(exported["schema_version"]));
  w.add_metadata("situate-run", meta);

  std::map<std::string, std::uint16_t> channels;
  // The channel of `topic`, made with the schema `schema_of()` gives on its first record.
  auto channel = [&](const std::string& topic, auto&& schema_of) {
    if (auto it = channels.find(topic); it != channels.end()) return it->second;
    const json schema = schema_of();
    const auto sid = w.add_schema(schema.value("title", topic), "jsonschema", dump_text(schema));
    return channels[topic] = w.add_channel(sid, topic, "json");
  };
  struct Pending {
    std::uint64_t time;
    std::uint16_t channel;
    const json* record;
  };
  std::vector<Pending> all;
  // The export's own lists (value() would copy them): the records' addresses must hold.
  auto records = [&](const char* list) -> const json& {
    static const json kNone = json::array();
    auto it = exported.find(list);
    return it != exported.end() && it->is_array() ? *it : kNone;
  };
  for (const json& r : records("cycles"))
    all.push_back({nanoseconds(r, "started_ms"), channel("/situate/cycles", cycle_schema), &r});
  for (const json& r : records("events")) {
    const std::string type = r.is_object() ? r.value("type", "unknown") : "unknown";
    all.push_back({nanoseconds(r, "time_ms"),
                   channel("/situate/events/" + type, [&] { return event_schema(type); }), &r});
  }
  for (const json& r : records("orders"))
    all.push_back({nanoseconds(r, "created_ms"), channel("/situate/orders", order_schema), &r});
  for (const json& r : records("help_requests"))
    all.push_back(
        {nanoseconds(r, "created_ms"), channel("/situate/help_requests", help_schema), &r});

  std::stable_sort(all.begin(), all.end(),
                   [](const Pending& a, const Pending& b) { return a.time < b.time; });
  std::map<std::uint16_t, std::uint32_t> sequence;
  for (const Pending& p : all) {
    const json& r = *p.record;
    const auto null = [](const json& v) { return v.is_null(); };
    if (!r.is_object() || std::none_of(r.begin(), r.end(), null)) {
      w.add_message(p.channel, ++sequence[p.channel], p.time, p.time, dump_text(r));
      continue;
    }
    json message = r;  // a help request not yet answered: no answer, no answered_ms
    for (auto it = message.begin(); it != message.end();)
      it = null(*it) ? message.erase(it) : std::next(it);
    w.add_message(p.channel, ++sequence[p.channel], p.time, p.time, dump_text(message));
  }
  return w.finish();
}

}  // namespace situate
