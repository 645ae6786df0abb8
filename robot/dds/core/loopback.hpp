#pragma once
// Every Situate program that opens DDS defaults to the shipped loopback configuration
// (deploy/cyclonedds-loopback.xml): no traffic off this machine unless an operator says so by
// setting CYCLONEDDS_URI. Cyclone reads CYCLONEDDS_URI when the first participant of a domain
// is created, so call this before that (DdsRobot's and SimNode's constructors do).
#include <string>

namespace situate::dds {

// A file that ships with Situate, by its path in the source tree ("deploy/x.xml"): looked up
// beside the executable's tree first (<repo>/build/bin/../../REL,
// <prefix>/bin/../share/situate/REL), then in the source tree this was built from. "" when none
// exists.
std::string find_shipped_file(const std::string& rel);

// find_shipped_file("deploy/cyclonedds-loopback.xml").
std::string find_loopback_config();

// Sets CYCLONEDDS_URI to file://<find_loopback_config()> when it is unset or empty, and
// returns the value in effect afterwards ("" when unset and no file was found: the caller
// should refuse to start rather than let Cyclone pick a network card).
std::string ensure_loopback_config();

}  // namespace situate::dds
