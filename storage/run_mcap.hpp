#pragma once
// One logged run as an MCAP file (storage/mcap_writer.hpp) that Foxglove opens: every record of
// RunRepository::export_run's JSON as a message with message encoding "json" on a channel per kind
// of record, each channel with a JSON Schema (schema encoding "jsonschema"):
//
//   /situate/events/<type>   the event log, one channel per event type (situation, emotion,
//                            cycle, order, help, robot: each robot command with its outcome)
//   /situate/cycles          the inference cycles with their trees, scores and timings
//   /situate/orders          the orders as they ended
//   /situate/help_requests   the help requests and their answers
//
// A message's data is the record's JSON as the export holds it, less its null fields (the
// JSON Schema subset Foxglove reads has no null: an unanswered help request has no answer); its
// log_time and publish_time are the record's time stamp in nanoseconds since the Unix epoch (an
// event's time_ms, a cycle's started_ms, an order's or help request's created_ms). Messages are
// in time order (the log's order among equal times); sequence counts from 1 on each channel.
// The run itself ({id, started_ms, domain, world, config}) is the file's Metadata record
// "situate-run". A kind with no record in the run has no channel.
#include <nlohmann/json.hpp>
#include <string>

namespace situate {

// `exported` is what RunRepository::export_run returned; `library` goes into the Header (who wrote
// it).
std::string run_to_mcap(const nlohmann::json& exported, const std::string& library);

}  // namespace situate
