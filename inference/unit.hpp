#pragma once
// Units of a product. A store holds several sodas; each is one object of the world the engine
// reasons about, so a misplaced soda and the sodas where they belong are different facts. A
// product's first unit is named by the product's id (the paper's store, one unit of each, reads
// as it always did); its k-th unit, k >= 2, is "<product>.k" (soda.2).
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <string_view>

namespace situate {

// "soda.2" -> "soda"; an id without a unit suffix is its own product ("soda" -> "soda").
std::string_view product_of(std::string_view unit);
// "soda.2" -> 2, "soda" -> 1.
std::size_t unit_index(std::string_view unit);
// ("soda", 1) -> "soda", ("soda", 3) -> "soda.3".
std::string unit_name(std::string_view product, std::size_t index);
// Whether `id` would read as a unit of another product ("soda.2"): a domain's item ids may
// not, so that every unit name has one product.
bool has_unit_suffix(std::string_view id);

// Units named in one list (a report, what was seen at one place): "soda.2" names that unit; a
// product's own id names its lowest-indexed unit the list has not named yet, so ["soda", "soda"]
// are two sodas, soda and soda.2.
class UnitNamer {
 public:
  // The unit, or "" when the list already named it.
  std::string name(const std::string& id);
  // Marks `unit` as named, so that no product's id names it (a unit seen elsewhere).
  void reserve(const std::string& unit);

 private:
  std::map<std::string, std::set<std::size_t>> used_;  // product -> its unit indices named
};

}  // namespace situate
