#pragma once
// Cyclone DDS's own log (its errors and warnings: a configuration it could not read, a network
// card it could not use) into the process's log (logging/logging.hpp), so that it has the
// same form, level and destination as Situate's lines, with "DDS: " before the message.
namespace situate::dds {

// Call once, before the first DDS entity; until then Cyclone writes to stderr itself.
void route_cyclone_log();

}  // namespace situate::dds
