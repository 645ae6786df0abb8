// The MCAP writer's bytes, read back by hand against the specification (https://mcap.dev/spec):
// the magic at both ends, each record's opcode and length, the chunk's inner records and
// message index, the summary's groups and their offsets, the Footer, and both CRC-32s.
// (tests/contract/mcap.test.mjs reads whole runs back with @mcap/core.)
#include "storage/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "storage/crc32.hpp"
#include "tests/storage/mcap_records.hpp"

namespace situate::mcap {
namespace {

using testing::le;
using testing::opcodes;
using testing::Record;
using testing::records;
using testing::string_at;

TEST(Crc32, MatchesTheCheckValueInAnySplit) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0u);
  Crc32 c;
  c.update("1234");
  c.update("56789");
  EXPECT_EQ(c.value(), 0xCBF43926u);
}

TEST(McapWriter, AnEmptyFileIsMagicHeaderDataEndSummaryFooterMagic) {
  Writer w({.profile = "", .library = "t"});
  const std::string f = w.finish();
  ASSERT_GE(f.size(), 16u);
  EXPECT_EQ(std::string_view(f).substr(0, 8), kMagic);
  EXPECT_EQ(std::string_view(f).substr(f.size() - 8), kMagic);
  const auto rs = records(f, 8, f.size() - 8);
  // Header, Data End, Statistics, one Summary Offset (for the Statistics), Footer.
  EXPECT_EQ(opcodes(rs), (std::vector<int>{0x01, 0x0F, 0x0B, 0x0E, 0x02}));
  EXPECT_EQ(rs[0].content.size(), 4u + 0 + 4 + 1);  // profile "", library "t"
  EXPECT_EQ(rs[1].content.size(), 4u);
  EXPECT_EQ(rs.back().content.size(), 20u);
}

TEST(McapWriter, ATinyFileHasTheSpecifiedLayout) {
  Writer w({.profile = "", .library = "situate-test"});
  const auto s = w.add_schema("t.Thing", "jsonschema", R"({"type":"object"})");
  EXPECT_EQ(s, 1);
  const auto unused_schema = w.add_schema("t.Unused", "jsonschema", "{}");
  const auto a = w.add_channel(s, "/a", "json");
  const auto b = w.add_channel(s, "/b", "json", {{"k", "v"}});
  const auto unused = w.add_channel(unused_schema, "/unused", "json");
  EXPECT_EQ(a, 0);
  EXPECT_EQ(b, 1);
  EXPECT_EQ(unused, 2);
  w.add_metadata("situate-run", {{"id", "7"}});
  w.add_message(a, 1, 1000, 1000, R"({"x":1})");
  w.add_message(b, 1, 2000, 2001, R"({"y":2})");
  w.add_message(a, 2, 3000, 3000, R"({"x":3})");
  const std::string f = w.finish();
  const std::string_view v(f);

  ASSERT_EQ(v.substr(0, 8), kMagic);
  ASSERT_EQ(v.substr(v.size() - 8), kMagic);
  EXPECT_EQ(static_cast<unsigned char>(f[0]), 0x89);

  // The Footer: the last 29 bytes before the magic.
  const std::size_t footer = f.size() - 8 - 29;
  ASSERT_EQ(f[footer], 0x02);
  ASSERT_EQ(le(v, footer + 1, 8), 20u);
  const std::uint64_t summary_start = le(v, footer + 9, 8);
  const std::uint64_t summary_offset_start = le(v, footer + 17, 8);
  const std::uint32_t summary_crc = static_cast<std::uint32_t>(le(v, footer + 25, 4));
  EXPECT_EQ(summary_crc, crc32(v.substr(summary_start, footer + 25 - summary_start)));

  // The data section: Header, Metadata, one Chunk, a Message Index per channel in it, Data End.
  const auto data = records(v, 8, summary_start);
  ASSERT_EQ(opcodes(data), (std::vector<int>{0x01, 0x0C, 0x06, 0x07, 0x07, 0x0F}));
  std::size_t at = 0;
  EXPECT_EQ(string_at(data[0].content, at), "");  // profile
  EXPECT_EQ(string_at(data[0].content, at), "situate-test");
  EXPECT_EQ(at, data[0].content.size());
  const Record& data_end = data.back();
  EXPECT_EQ(le(data_end.content, 0, 4), crc32(v.substr(0, data_end.offset)));

  // The chunk: times, sizes, CRC, no compression; inside, Schema, Channel, Message, Channel,
  // Message, Message (the unused schema and channel are nowhere).
  const std::string_view chunk = data[2].content;
  EXPECT_EQ(le(chunk, 0, 8), 1000u);
  EXPECT_EQ(le(chunk, 8, 8), 3000u);
  const std::uint64_t uncompressed = le(chunk, 16, 8);
  EXPECT_EQ(le(chunk, 28, 4), 0u);  // compression ""
  EXPECT_EQ(le(chunk, 32, 8), uncompressed);
  const std::string_view inner = chunk.substr(40);
  ASSERT_EQ(inner.size(), uncompressed);
  EXPECT_EQ(le(chunk, 24, 4), crc32(inner));
  const auto in = records(inner, 0, inner.size());
  ASSERT_EQ(opcodes(in), (std::vector<int>{0x03, 0x04, 0x05, 0x04, 0x05, 0x05}));
  EXPECT_EQ(le(in[0].content, 0, 2), 1u);  // schema id
  at = 2;
  EXPECT_EQ(string_at(in[0].content, at), "t.Thing");
  EXPECT_EQ(string_at(in[0].content, at), "jsonschema");
  EXPECT_EQ(string_at(in[0].content, at), R"({"type":"object"})");
  EXPECT_EQ(le(in[1].content, 0, 2), 0u);  // channel id
  EXPECT_EQ(le(in[1].content, 2, 2), 1u);  // its schema
  at = 4;
  EXPECT_EQ(string_at(in[1].content, at), "/a");
  EXPECT_EQ(string_at(in[1].content, at), "json");
  EXPECT_EQ(le(in[1].content, at, 4), 0u);  // no metadata
  at = 4;
  EXPECT_EQ(string_at(in[3].content, at), "/b");
  EXPECT_EQ(string_at(in[3].content, at), "json");
  EXPECT_EQ(le(in[3].content, at, 4), 4u + 1 + 4 + 1);  // {k: v}
  // Message: channel, sequence, log_time, publish_time, then the data to the end.
  const std::string_view m = in[4].content;
  EXPECT_EQ(le(m, 0, 2), 1u);
  EXPECT_EQ(le(m, 2, 4), 1u);
  EXPECT_EQ(le(m, 6, 8), 2000u);
  EXPECT_EQ(le(m, 14, 8), 2001u);
  EXPECT_EQ(m.substr(22), R"({"y":2})");

  // Message Index of channel 0: two (log_time, offset into the chunk's records) pairs.
  const std::string_view mi = data[3].content;
  EXPECT_EQ(le(mi, 0, 2), 0u);
  ASSERT_EQ(le(mi, 2, 4), 32u);
  EXPECT_EQ(le(mi, 6, 8), 1000u);
  EXPECT_EQ(le(mi, 14, 8), in[2].offset);
  EXPECT_EQ(le(mi, 22, 8), 3000u);
  EXPECT_EQ(le(mi, 30, 8), in[5].offset);

  // The summary: Schema, Channel x2, Statistics, Metadata Index, Chunk Index.
  const auto summary = records(v, summary_start, summary_offset_start);
  ASSERT_EQ(opcodes(summary), (std::vector<int>{0x03, 0x04, 0x04, 0x0B, 0x0D, 0x08}));
  EXPECT_EQ(summary[0].content, in[0].content);
  EXPECT_EQ(summary[1].content, in[1].content);
  EXPECT_EQ(summary[2].content, in[3].content);
  const std::string_view st = summary[3].content;
  EXPECT_EQ(le(st, 0, 8), 3u);   // messages
  EXPECT_EQ(le(st, 8, 2), 1u);   // schemas
  EXPECT_EQ(le(st, 10, 4), 2u);  // channels
  EXPECT_EQ(le(st, 14, 4), 0u);  // attachments
  EXPECT_EQ(le(st, 18, 4), 1u);  // metadata
  EXPECT_EQ(le(st, 22, 4), 1u);  // chunks
  EXPECT_EQ(le(st, 26, 8), 1000u);
  EXPECT_EQ(le(st, 34, 8), 3000u);
  ASSERT_EQ(le(st, 42, 4), 20u);  // {0: 2, 1: 1}
  EXPECT_EQ(le(st, 46, 2), 0u);
  EXPECT_EQ(le(st, 48, 8), 2u);
  EXPECT_EQ(le(st, 56, 2), 1u);
  EXPECT_EQ(le(st, 58, 8), 1u);
  const std::string_view md = summary[4].content;
  EXPECT_EQ(le(md, 0, 8), data[1].offset);
  EXPECT_EQ(le(md, 8, 8), data[1].content.size() + 9);
  const std::string_view ci = summary[5].content;
  EXPECT_EQ(le(ci, 0, 8), 1000u);
  EXPECT_EQ(le(ci, 8, 8), 3000u);
  EXPECT_EQ(le(ci, 16, 8), data[2].offset);
  EXPECT_EQ(le(ci, 24, 8), data[2].content.size() + 9);
  ASSERT_EQ(le(ci, 32, 4), 20u);  // {0: offset, 1: offset}
  EXPECT_EQ(le(ci, 38, 8), data[3].offset);
  EXPECT_EQ(le(ci, 48, 8), data[4].offset);
  EXPECT_EQ(le(ci, 56, 8), data[3].content.size() + data[4].content.size() + 18);

  // Summary Offsets: one per group, pointing at it.
  const auto offsets = records(v, summary_offset_start, footer);
  ASSERT_EQ(offsets.size(), 5u);
  const std::vector<std::pair<int, std::pair<std::size_t, std::size_t>>> groups = {
      {0x03, {0, 1}}, {0x04, {1, 3}}, {0x0B, {3, 4}}, {0x0D, {4, 5}}, {0x08, {5, 6}}};
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const auto& [op, range] = groups[i];
    const std::string_view o = offsets[i].content;
    EXPECT_EQ(offsets[i].op, 0x0E);
    EXPECT_EQ(static_cast<unsigned char>(o[0]), op);
    const std::size_t start = summary[range.first].offset;
    const std::size_t end =
        range.second < summary.size() ? summary[range.second].offset : summary_offset_start;
    EXPECT_EQ(le(o, 1, 8), start) << "group " << op;
    EXPECT_EQ(le(o, 9, 8), end - start) << "group " << op;
  }
}

TEST(McapWriter, ClosesAChunkAtItsSizeAndIndexesEach) {
  Writer w({.profile = "", .library = "t", .chunk_size = 64});
  const auto c = w.add_channel(0, "/raw", "json");
  for (std::uint32_t i = 1; i <= 4; ++i)  // one message fills a chunk
    w.add_message(c, i, std::uint64_t{i} * 10, std::uint64_t{i} * 10, std::string(50, 'x'));
  const std::string f = w.finish();
  const std::size_t footer = f.size() - 8 - 29;
  const auto summary_start = le(f, footer + 9, 8);
  const auto data = records(f, 8, summary_start);
  EXPECT_EQ(opcodes(data),
            (std::vector<int>{0x01, 0x06, 0x07, 0x06, 0x07, 0x06, 0x07, 0x06, 0x07, 0x0F}));
  const auto summary = records(f, summary_start, le(f, footer + 17, 8));
  // No schema (schema id 0), one channel, the statistics, four chunk indexes.
  EXPECT_EQ(opcodes(summary), (std::vector<int>{0x04, 0x0B, 0x08, 0x08, 0x08, 0x08}));
}

TEST(McapWriter, RefusesUnknownIds) {
  Writer w({});
  EXPECT_THROW(w.add_channel(3, "/x", "json"), std::logic_error);
  EXPECT_THROW(w.add_message(0, 1, 0, 0, "{}"), std::logic_error);
}

}  // namespace
}  // namespace situate::mcap
