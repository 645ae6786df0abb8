// A logged run as MCAP (storage/run_mcap.hpp): a channel per kind of record with its JSON
// Schema, every record of the export as one message at its time. (tests/contract/mcap.test.mjs
// reads a whole run of the real server back with @mcap/core.)
#include "storage/run_mcap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "tests/storage/mcap_records.hpp"

namespace situate {
namespace {

using mcap::testing::le;
using mcap::testing::records;
using mcap::testing::string_at;
using nlohmann::json;

struct Read {
  std::map<std::uint64_t, std::string> topics;       // by channel id
  std::map<std::uint64_t, json> schemas;             // by schema id
  std::map<std::uint64_t, std::uint64_t> schema_of;  // channel -> schema
  struct Message {
    std::uint64_t channel, sequence, log_time, publish_time;
    json data;
  };
  std::vector<Message> messages;
  std::map<std::string, std::string> metadata;
};

// The data section's records, the chunks' opened.
Read read(const std::string& f) {
  Read out;
  const std::size_t footer = f.size() - 8 - 29;
  for (const auto& r : records(f, 8, le(f, footer + 9, 8))) {
    if (r.op == 0x0C) {
      std::size_t at = 0;
      EXPECT_EQ(string_at(r.content, at), "situate-run");
      const std::size_t end = at + 4 + le(r.content, at, 4);
      at += 4;
      while (at < end) {
        std::string k = string_at(r.content, at);
        out.metadata[k] = string_at(r.content, at);
      }
    }
    if (r.op != 0x06) continue;
    const std::string_view inner = r.content.substr(40);
    for (const auto& x : records(inner, 0, inner.size())) {
      std::size_t at = 2;
      if (x.op == 0x03) {
        const std::string name = string_at(x.content, at);
        EXPECT_EQ(string_at(x.content, at), "jsonschema");
        out.schemas[le(x.content, 0, 2)] = json::parse(string_at(x.content, at));
        EXPECT_EQ(out.schemas[le(x.content, 0, 2)]["title"], name);
      } else if (x.op == 0x04) {
        at = 4;
        out.topics[le(x.content, 0, 2)] = string_at(x.content, at);
        EXPECT_EQ(string_at(x.content, at), "json");
        out.schema_of[le(x.content, 0, 2)] = le(x.content, 2, 2);
      } else if (x.op == 0x05) {
        out.messages.push_back({le(x.content, 0, 2), le(x.content, 2, 4), le(x.content, 6, 8),
                                le(x.content, 14, 8), json::parse(x.content.substr(22))});
      }
    }
  }
  return out;
}

json event(int id, std::int64_t ms, const std::string& type, json payload) {
  return {{"id", id}, {"run_id", 4}, {"time_ms", ms}, {"type", type}, {"payload", payload}};
}

TEST(RunMcap, AChannelPerKindOfRecordAndAMessagePerRecordInTimeOrder) {
  const json exported = {
      {"format", "situate-run"},
      {"schema_version", 3},
      {"run",
       {{"id", 4},
        {"started_ms", 1000},
        {"domain", "d.json"},
        {"world", "w.json"},
        {"config", {{"robot", "sim"}}}}},
      {"cycles", json::array({json{{"id", 9}, {"run_id", 4}, {"started_ms", 1200}}})},
      {"events", json::array({event(1, 1100, "situation", {{"situation", "wait"}}),
                              event(2, 1300, "robot", {{"command", "move(shelf1)"}}),
                              event(3, 1300, "robot", {{"command", "search(soda)"}}),
                              event(4, 1250, "cycle", {{"number", 1}})})},
      {"orders",
       json::array({json{{"id", 5}, {"run_id", 4}, {"item", "soda"}, {"created_ms", 1050}}})},
      {"help_requests", json::array()}};
  const std::string f = run_to_mcap(exported, "situate-test 1.0");
  const Read r = read(f);

  std::set<std::string> topics;
  for (const auto& [_, t] : r.topics) topics.insert(t);
  // No help requests: no channel for them.
  EXPECT_EQ(topics, (std::set<std::string>{"/situate/cycles", "/situate/events/situation",
                                           "/situate/events/robot", "/situate/events/cycle",
                                           "/situate/orders"}));
  EXPECT_EQ(r.schemas.size(), topics.size());
  EXPECT_EQ(r.schemas.at(r.schema_of.at(0))["title"], "situate.cycle");

  // Time order; the log's order among equal times; sequences per channel; ns.
  const std::vector<std::pair<std::string, json>> want = {
      {"/situate/orders", exported["orders"][0]},
      {"/situate/events/situation", exported["events"][0]},
      {"/situate/cycles", exported["cycles"][0]},
      {"/situate/events/cycle", exported["events"][3]},
      {"/situate/events/robot", exported["events"][1]},
      {"/situate/events/robot", exported["events"][2]}};
  ASSERT_EQ(r.messages.size(), want.size());
  const std::vector<std::uint64_t> times = {1050, 1100, 1200, 1250, 1300, 1300};
  const std::vector<std::uint64_t> sequences = {1, 1, 1, 1, 1, 2};
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(r.topics.at(r.messages[i].channel), want[i].first);
    EXPECT_EQ(r.messages[i].data, want[i].second);
    EXPECT_EQ(r.messages[i].log_time, times[i] * 1'000'000);
    EXPECT_EQ(r.messages[i].publish_time, r.messages[i].log_time);
    EXPECT_EQ(r.messages[i].sequence, sequences[i]);
  }
  EXPECT_EQ(r.metadata.at("id"), "4");
  EXPECT_EQ(r.metadata.at("domain"), "d.json");
  EXPECT_EQ(json::parse(r.metadata.at("config")), exported["run"]["config"]);
  EXPECT_EQ(r.metadata.at("format"), "situate-run");
  EXPECT_EQ(r.metadata.at("schema_version"), "3");
}

TEST(RunMcap, ANullFieldIsLeftOut) {
  const json help = {
      {"id", 1},           {"run_id", 1},     {"question", "where(soda)"}, {"status", "pending"},
      {"answer", nullptr}, {"created_ms", 7}, {"answered_ms", nullptr}};
  const json exported = {{"run", {{"id", 1}}}, {"help_requests", json::array({help})}};
  const Read r = read(run_to_mcap(exported, "x"));
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_EQ(r.topics.at(r.messages[0].channel), "/situate/help_requests");
  json want = help;
  want.erase("answer");
  want.erase("answered_ms");
  EXPECT_EQ(r.messages[0].data, want);
  // Foxglove's reader takes no null and no union of types: the schema has neither.
  const json& schema = r.schemas.begin()->second;
  EXPECT_EQ(schema["properties"]["answer"]["type"], "string");
  EXPECT_EQ(schema["properties"]["answered_ms"]["type"], "number");
  EXPECT_EQ(std::count(schema["required"].begin(), schema["required"].end(), "answer"), 0);
}

TEST(RunMcap, TheSameRunGivesTheSameBytes) {
  const json exported = {{"run", {{"id", 1}}},
                         {"events", json::array({event(1, 5, "emotion", {{"to", "joy"}})})}};
  EXPECT_EQ(run_to_mcap(exported, "x"), run_to_mcap(exported, "x"));
}

}  // namespace
}  // namespace situate
