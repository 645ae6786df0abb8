#pragma once
// The package design of an item: a labelled box front generated from the item's name alone,
// the same on every run, so any domain's items get one without image files. It is what the
// simulated shelves show and what the recognizer learns its templates from.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string_view>

namespace situate::vision {

// Template size in pixels (a portrait box front, 3:4).
inline constexpr int kPackageWidth = 210;
inline constexpr int kPackageHeight = 280;

// A stable 64-bit hash of a name (FNV-1a), the seed of its design.
std::uint64_t name_seed(std::string_view name);

// The front of the package of `name`: colours, a texture, shapes, a code strip and a barcode
// drawn from name_seed(name), and the name printed in a band. CV_8UC3, kPackageWidth x
// kPackageHeight.
cv::Mat package_design(std::string_view name);

}  // namespace situate::vision
