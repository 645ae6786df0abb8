#include "inference/unit.hpp"

#include <charconv>

namespace situate {

namespace {
// The index of a unit suffix ".k" (k >= 2, no leading zero) at the end of `id`, or 0.
std::size_t suffix_index(std::string_view id) {
  const auto dot = id.rfind('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 >= id.size() || id[dot + 1] == '0')
    return 0;
  std::size_t k = 0;
  const char* first = id.data() + dot + 1;
  const char* last = id.data() + id.size();
  const auto [end, ec] = std::from_chars(first, last, k);
  if (ec != std::errc() || end != last || k < 2) return 0;
  return k;
}
}  // namespace

std::string_view product_of(std::string_view unit) {
  return suffix_index(unit) ? unit.substr(0, unit.rfind('.')) : unit;
}

std::size_t unit_index(std::string_view unit) {
  const std::size_t k = suffix_index(unit);
  return k ? k : 1;
}

std::string unit_name(std::string_view product, std::size_t index) {
  std::string out(product);
  if (index >= 2) out += "." + std::to_string(index);
  return out;
}

bool has_unit_suffix(std::string_view id) {
  const auto dot = id.rfind('.');
  if (dot == std::string_view::npos || dot + 1 >= id.size()) return false;
  for (std::size_t i = dot + 1; i < id.size(); ++i)
    if (id[i] < '0' || id[i] > '9') return false;
  return true;
}

void UnitNamer::reserve(const std::string& unit) {
  used_[std::string(product_of(unit))].insert(unit_index(unit));
}

std::string UnitNamer::name(const std::string& id) {
  std::set<std::size_t>& used = used_[std::string(product_of(id))];
  if (product_of(id) != id) return used.insert(unit_index(id)).second ? id : std::string();
  std::size_t k = 1;
  while (used.count(k)) ++k;
  used.insert(k);
  return unit_name(id, k);
}

}  // namespace situate
