#pragma once
// A writer of MCAP files (https://mcap.dev/spec, major version 0), the container Foxglove and
// rosbag2 read: the file is built in memory and returned whole by finish().
//
// Layout: magic, Header, then the data section (Metadata records outside chunks; Schema,
// Channel and Message records in uncompressed Chunks, each chunk followed by one Message Index
// per channel in it), Data End with the data section's CRC-32, the summary (every Schema and
// Channel written, one Statistics, the Metadata Indexes, the Chunk Indexes: grouped by opcode),
// one Summary Offset per group, the Footer with the summary's CRC-32, magic. A Schema or Channel
// is written into the chunk of the first message that needs it; one no message used appears
// nowhere. Messages should come in log_time order (indexed readers merge chunks by time).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace situate::mcap {

// The record types (the spec's "op=0x..").
enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// The first and last eight bytes of every file: 0x89 "MCAP" '0' (the major version) CR LF.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

// A Map<string, string>, written in this order; keys must be unique.
using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct WriterOptions {
  std::string profile;  // the Header's profile: "" for none of the well-known ones (ros1, ros2)
  std::string library;  // the Header's library: who wrote the file, free-form
  // A chunk is closed once its records reach this many bytes (one message may exceed it).
  std::size_t chunk_size = std::size_t{1} << 20;
};

class Writer {
 public:
  explicit Writer(WriterOptions options);

  // Ids from 1 (0 means "no schema"). `encoding` is a well-known schema encoding such as
  // "jsonschema"; `data` the schema's text.
  std::uint16_t add_schema(std::string name, std::string encoding, std::string data);
  // Ids from 0. schema_id 0: messages without a schema; otherwise one add_schema returned
  // (std::logic_error if not). `message_encoding` is e.g. "json".
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic,
                            std::string message_encoding, KeyValues metadata = {});
  // A Metadata record in the data section (the open chunk is closed first), indexed in the
  // summary.
  void add_metadata(const std::string& name, const KeyValues& values);
  // One message on a channel add_channel returned (std::logic_error if not). Times are
  // nanoseconds since the Unix epoch.
  void add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, std::string_view data);

  // Ends the data section, writes the summary and the footer, and returns the whole file.
  // Call once: the writer is spent afterwards.
  std::string finish();

 private:
  struct SchemaInfo {
    std::string name, encoding, data;
    bool written = false;
  };
  struct ChannelInfo {
    std::uint16_t schema_id = 0;
    std::string topic, message_encoding;
    KeyValues metadata;
    bool written = false;
    std::uint64_t messages = 0;
  };
  struct ChunkIndexInfo {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0, records_size = 0;
  };
  struct MetadataIndexInfo {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };

  void close_chunk();

  WriterOptions options_;
  std::string out_;                    // the file so far
  std::vector<SchemaInfo> schemas_;    // id - 1
  std::vector<ChannelInfo> channels_;  // id
  // The open chunk: its records, time range and each channel's (log_time, offset) pairs.
  std::string chunk_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndexInfo> chunks_;
  std::vector<MetadataIndexInfo> metadata_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
};

}  // namespace situate::mcap
