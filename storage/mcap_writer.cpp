#include "storage/mcap_writer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "storage/crc32.hpp"

namespace situate::mcap {

namespace {

// The spec's serialization: little-endian integers, strings and byte arrays with a uint32
// length, maps and arrays with a uint32 byte length before their entries.
void put_u8(std::string& out, std::uint8_t v) {
  out.push_back(static_cast<char>(v));
}
template <class T>
void put_le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void put_u16(std::string& out, std::uint16_t v) {
  put_le(out, v);
}
void put_u32(std::string& out, std::uint32_t v) {
  put_le(out, v);
}
void put_u64(std::string& out, std::uint64_t v) {
  put_le(out, v);
}
std::uint32_t length32(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("MCAP: a string, map or array of more than 4 GiB");
  return static_cast<std::uint32_t>(n);
}
void put_string(std::string& out, std::string_view s) {
  put_u32(out, length32(s.size()));
  out.append(s);
}
void put_key_values(std::string& out, const KeyValues& kv) {
  std::string body;
  for (const auto& [k, v] : kv) {
    put_string(body, k);
    put_string(body, v);
  }
  put_u32(out, length32(body.size()));
  out += body;
}

// <opcode><uint64 content length><content>; returns the record's whole length.
std::uint64_t put_record(std::string& out, Opcode op, std::string_view content) {
  put_u8(out, static_cast<std::uint8_t>(op));
  put_u64(out, content.size());
  out.append(content);
  return 1 + 8 + content.size();
}

std::string schema_content(std::uint16_t id, std::string_view name, std::string_view encoding,
                           std::string_view data) {
  std::string c;
  put_u16(c, id);
  put_string(c, name);
  put_string(c, encoding);
  put_string(c, data);  // uint32 length-prefixed bytes
  return c;
}

std::string channel_content(std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                            std::string_view encoding, const KeyValues& metadata) {
  std::string c;
  put_u16(c, id);
  put_u16(c, schema_id);
  put_string(c, topic);
  put_string(c, encoding);
  put_key_values(c, metadata);
  return c;
}

}  // namespace

Writer::Writer(WriterOptions options) : options_(std::move(options)) {
  out_.append(kMagic);
  std::string header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  put_record(out_, Opcode::kHeader, header);
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::logic_error("MCAP: too many schemas");
  schemas_.push_back({std::move(name), std::move(encoding), std::move(data)});
  return static_cast<std::uint16_t>(schemas_.size());
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic,
                                  std::string message_encoding, KeyValues metadata) {
  if (schema_id > schemas_.size())
    throw std::logic_error("MCAP: channel " + topic + " names an unknown schema");
  if (channels_.size() > std::numeric_limits<std::uint16_t>::max())
    throw std::logic_error("MCAP: too many channels");
  channels_.push_back(
      {schema_id, std::move(topic), std::move(message_encoding), std::move(metadata)});
  return static_cast<std::uint16_t>(channels_.size() - 1);
}

void Writer::add_metadata(const std::string& name, const KeyValues& values) {
  close_chunk();
  std::string c;
  put_string(c, name);
  put_key_values(c, values);
  const std::uint64_t offset = out_.size();
  metadata_.push_back({offset, put_record(out_, Opcode::kMetadata, c), name});
}

void Writer::add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                         std::uint64_t publish_time, std::string_view data) {
  if (channel_id >= channels_.size())
    throw std::logic_error("MCAP: a message on unknown channel " + std::to_string(channel_id));
  ChannelInfo& ch = channels_[channel_id];
  if (!ch.written) {
    if (ch.schema_id != 0 && !schemas_[ch.schema_id - 1].written) {
      const SchemaInfo& s = schemas_[ch.schema_id - 1];
      put_record(chunk_, Opcode::kSchema, schema_content(ch.schema_id, s.name, s.encoding, s.data));
      schemas_[ch.schema_id - 1].written = true;
    }
    put_record(
        chunk_, Opcode::kChannel,
        channel_content(channel_id, ch.schema_id, ch.topic, ch.message_encoding, ch.metadata));
    ch.written = true;
  }
  const bool first_in_chunk = chunk_index_.empty();
  chunk_start_time_ = first_in_chunk ? log_time : std::min(chunk_start_time_, log_time);
  chunk_end_time_ = first_in_chunk ? log_time : std::max(chunk_end_time_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  std::string c;
  put_u16(c, channel_id);
  put_u32(c, sequence);
  put_u64(c, log_time);
  put_u64(c, publish_time);
  c.append(data);  // the rest of the record: Message is never extended
  put_record(chunk_, Opcode::kMessage, c);

  start_time_ = message_count_ == 0 ? log_time : std::min(start_time_, log_time);
  end_time_ = message_count_ == 0 ? log_time : std::max(end_time_, log_time);
  ++message_count_;
  ++ch.messages;
  if (chunk_.size() >= options_.chunk_size) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_.empty()) return;
  ChunkIndexInfo info;
  info.start_time = chunk_start_time_;
  info.end_time = chunk_end_time_;
  info.offset = out_.size();
  info.records_size = chunk_.size();
  std::string c;
  put_u64(c, chunk_start_time_);
  put_u64(c, chunk_end_time_);
  put_u64(c, chunk_.size());  // uncompressed size
  put_u32(c, crc32(chunk_));
  put_string(c, "");  // no compression
  put_u64(c, chunk_.size());
  c += chunk_;
  info.length = put_record(out_, Opcode::kChunk, c);
  const std::uint64_t indexes_start = out_.size();
  for (const auto& [channel, entries] : chunk_index_) {
    info.message_index_offsets[channel] = out_.size();
    std::string m;
    put_u16(m, channel);
    put_u32(m, length32(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      put_u64(m, time);
      put_u64(m, offset);
    }
    put_record(out_, Opcode::kMessageIndex, m);
  }
  info.message_index_length = out_.size() - indexes_start;
  chunks_.push_back(std::move(info));
  chunk_.clear();
  chunk_index_.clear();
}

std::string Writer::finish() {
  close_chunk();
  std::string data_end;
  put_u32(data_end, crc32(out_));  // every byte before Data End, the magic and Header too
  put_record(out_, Opcode::kDataEnd, data_end);

  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const std::uint64_t summary_start = out_.size();
  auto group = [&](Opcode op, auto&& write) {
    const std::uint64_t start = out_.size();
    write();
    if (out_.size() > start) groups.push_back({op, start, out_.size() - start});
  };
  group(Opcode::kSchema, [&] {
    for (std::size_t i = 0; i < schemas_.size(); ++i)
      if (schemas_[i].written)
        put_record(out_, Opcode::kSchema,
                   schema_content(static_cast<std::uint16_t>(i + 1), schemas_[i].name,
                                  schemas_[i].encoding, schemas_[i].data));
  });
  group(Opcode::kChannel, [&] {
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const ChannelInfo& ch = channels_[i];
      if (ch.written)
        put_record(out_, Opcode::kChannel,
                   channel_content(static_cast<std::uint16_t>(i), ch.schema_id, ch.topic,
                                   ch.message_encoding, ch.metadata));
    }
  });
  group(Opcode::kStatistics, [&] {
    std::uint16_t schema_count = 0;
    for (const auto& s : schemas_)
      if (s.written) ++schema_count;
    std::uint32_t channel_count = 0;
    std::string counts;
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      if (!channels_[i].written) continue;
      ++channel_count;
      put_u16(counts, static_cast<std::uint16_t>(i));
      put_u64(counts, channels_[i].messages);
    }
    std::string c;
    put_u64(c, message_count_);
    put_u16(c, schema_count);
    put_u32(c, channel_count);
    put_u32(c, 0);  // attachments
    put_u32(c, static_cast<std::uint32_t>(metadata_.size()));
    put_u32(c, static_cast<std::uint32_t>(chunks_.size()));
    put_u64(c, start_time_);
    put_u64(c, end_time_);
    put_u32(c, length32(counts.size()));
    c += counts;
    put_record(out_, Opcode::kStatistics, c);
  });
  group(Opcode::kMetadataIndex, [&] {
    for (const auto& m : metadata_) {
      std::string c;
      put_u64(c, m.offset);
      put_u64(c, m.length);
      put_string(c, m.name);
      put_record(out_, Opcode::kMetadataIndex, c);
    }
  });
  group(Opcode::kChunkIndex, [&] {
    for (const auto& k : chunks_) {
      std::string c;
      put_u64(c, k.start_time);
      put_u64(c, k.end_time);
      put_u64(c, k.offset);
      put_u64(c, k.length);
      std::string offsets;
      for (const auto& [channel, offset] : k.message_index_offsets) {
        put_u16(offsets, channel);
        put_u64(offsets, offset);
      }
      put_u32(c, length32(offsets.size()));
      c += offsets;
      put_u64(c, k.message_index_length);
      put_string(c, "");
      put_u64(c, k.records_size);  // compressed size: as stored
      put_u64(c, k.records_size);  // uncompressed size
      put_record(out_, Opcode::kChunkIndex, c);
    }
  });

  const std::uint64_t summary_offset_start = out_.size();
  for (const Group& g : groups) {
    std::string c;
    put_u8(c, static_cast<std::uint8_t>(g.op));
    put_u64(c, g.start);
    put_u64(c, g.length);
    put_record(out_, Opcode::kSummaryOffset, c);
  }

  // The Footer's CRC covers the summary, the summary offsets and the Footer up to the CRC.
  put_u8(out_, static_cast<std::uint8_t>(Opcode::kFooter));
  put_u64(out_, 8 + 8 + 4);
  put_u64(out_, summary_start);
  put_u64(out_, summary_offset_start);
  put_u32(out_, crc32(std::string_view(out_).substr(summary_start)));
  out_.append(kMagic);
  return std::move(out_);
}

}  // namespace situate::mcap
