#include "storage/run_mcap.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include "schemas/json_io.hpp"
#include "storage/mcap_writer.hpp"

namespace situate {

using nlohmann::json;

namespace {

// ---- The channels' JSON Schemas: what the store writes (storage/event_json.cpp,
// to_json in storage/store.cpp). Open: a later field does not make an old reader's schema wrong.

json of_type(const char* type) {
  return {{"type", type}};
}

json strings() {
  return {{"type", "array"}, {"items", of_type("string")}};
}

json numbers() {
  return {{"type", "array"}, {"items", of_type("number")}};
}

json object(const char* title, const char* description, json properties) {
  std::vector<std::string> required;
  for (const auto& [name, _] : properties.items()) required.push_back(name);
  json j = {{"type", "object"}, {"properties", std::move(properties)}, {"required", required}};
  if (title) j["title"] = title;
  if (description) j["description"] = description;
  return j;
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
                   {"gesture", numbers()}});
  if (type == "cycle")
    return object(nullptr, "an inference cycle, summed up (the trees are on /situate/cycles)",
                  {{"number", of_type("integer")},
                   {"task", s},
                   {"situation", s},
                   {"trigger", s},
                   {"ok", of_type("boolean")},
                   {"diagnosis", strings()},
                   {"decision", strings()},
                   {"plan", strings()},
                   {"microseconds", of_type("number")}});
  if (type == "order")
    return object(nullptr, "a change of an order's status",
                  {{"order_id", s}, {"content", s}, {"status", s}, {"reason", s}});
  if (type == "help") {
    json j = object(nullptr, "a help request raised, answered or expired",
                    {{"request_id", of_type("integer")},
                     {"task", s},
                     {"situation", s},
                     {"question", s},
                     {"reason", s},
                     {"answered", of_type("boolean")},
                     {"answer", s}});
    j["required"].erase(std::find(j["required"].begin(), j["required"].end(), "answer"));
    return j;
  }
  if (type == "robot")
    return object(nullptr,
                  "a command given to the robot and its outcome (failure none: it succeeded); "
                  "also the link's and the reactive systems' changes (commands link, reactive)",
                  {{"command", s}, {"failure", s}, {"detail", s}});
  return of_type("object");
}

json event_schema(const std::string& type) {
  const std::string title = "situate.events." + type;
  return object(title.c_str(), "one event of a run's log",
                {{"id", of_type("integer")},
                 {"run_id", of_type("integer")},
                 {"time_ms", of_type("integer")},
                 {"type", {{"type", "string"}, {"const", type}}},
                 {"payload", payload_schema(type)}});
}

json cycle_schema() {
  const json s = of_type("string");
  const json obj = of_type("object");
  return object(
      "situate.cycle", "one daily-life inference cycle with its trees",
      {{"id", of_type("integer")},
       {"run_id", of_type("integer")},
       {"number", of_type("integer")},
       {"started_ms", of_type("integer")},
       {"task", s},
       {"situation", s},
       {"trigger", s},
       {"outcome", s},
       {"ok", of_type("boolean")},
       {"observation", obj},
       {"chosen", object(nullptr, "the chosen paths",
                         {{"diagnosis", strings()}, {"decision", strings()}, {"plan", strings()}})},
       {"scores", obj},
       {"timings", obj},
       {"emotions", of_type("array")},
       {"trees", obj}});
}

json order_schema() {
  const json s = of_type("string");
  return object("situate.order", "an order as it ended (or stands)",
                {{"id", of_type("integer")},
                 {"run_id", of_type("integer")},
                 {"item", s},
                 {"status", s},
                 {"reason", s},
                 {"created_ms", of_type("integer")},
                 {"updated_ms", of_type("integer")},
                 {"client_role", s},
                 {"client", s}});
}

json help_schema() {
  const json s = of_type("string");
  return object("situate.help_request", "a help request and its answer",
                {{"id", of_type("integer")},
                 {"run_id", of_type("integer")},
                 {"request_id", of_type("integer")},
                 {"task", s},
                 {"situation", s},
                 {"question", s},
                 {"reason", s},
                 {"status", s},
                 {"answer", {{"type", {"string", "null"}}}},
                 {"created_ms", of_type("integer")},
                 {"answered_ms", {{"type", {"integer", "null"}}}}});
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
  for (const Pending& p : all)
    w.add_message(p.channel, ++sequence[p.channel], p.time, p.time, dump_text(*p.record));
  return w.finish();
}

}  // namespace situate
