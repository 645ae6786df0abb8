// The domain's places and things: locations, travel costs, categories, items, the catalogue
// and the robot (arms, home, handover places).
#include <map>
#include <utility>

#include "inference/unit.hpp"
#include "schemas/domain_reader.hpp"

namespace situate::domain_reading {

void DomainReader::read_locations(const json& list, Domain& d) {
  const Ptr p{"/locations"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    Location loc;
    loc.id = list[i].at("id").get<std::string>();
    add_id(locations_, loc.id, i, p, "location");
    const json& pos = list[i].at("position");
    loc.position = Eigen::Vector2d(pos[0].get<double>(), pos[1].get<double>());
    d.locations.push_back(std::move(loc));
  }
}

void DomainReader::read_travel_costs(const json& list, Domain& d) {
  const Ptr p{"/travel_costs"};
  std::map<std::pair<std::string, std::string>, std::size_t> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto from = list[i].at("from").get<std::string>();
    const auto to = list[i].at("to").get<std::string>();
    require_known(locations_, from, p / i / "from", "location");
    require_known(locations_, to, p / i / "to", "location");
    if (from == to) fail(p / i / "to", "a travel cost from '" + from + "' to itself");
    // Costs hold both ways, so a pair may be given once.
    const auto key = std::minmax(from, to);
    const auto [it, fresh] = seen.emplace(std::make_pair(key.first, key.second), i);
    if (!fresh) {
      fail(p / i, "the travel cost between '" + from + "' and '" + to + "' is already given at " +
                      (p / it->second).s);
    }
    const double cost = list[i].at("cost").get<double>();
    d.travel_costs[{from, to}] = cost;
    d.travel_costs[{to, from}] = cost;
  }
}

void DomainReader::read_categories(const json& list, Domain& d) {
  const Ptr p{"/categories"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    Category c;
    c.id = list[i].at("id").get<std::string>();
    add_id(categories_, c.id, i, p, "category");
    c.location = list[i].at("location").get<std::string>();
    require_known(locations_, c.location, p / i / "location", "location");
    d.categories.push_back(std::move(c));
  }
}

void DomainReader::read_items(const json& list, Domain& d) {
  const Ptr p{"/items"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    Item item;
    item.id = list[i].at("id").get<std::string>();
    if (has_unit_suffix(item.id))
      fail(p / i / "id", "an item id may not end in '.' and digits ('" + item.id +
                             "'): that names a unit of a product (soda.2)");
    add_id(items_, item.id, i, p, "item");
    item.category = list[i].at("category").get<std::string>();
    require_known(categories_, item.category, p / i / "category", "category");
    if (list[i].contains("attributes")) {
      for (const auto& [name, value] : list[i]["attributes"].items()) {
        item.attributes[name] = value.get<double>();
      }
    }
    d.items.push_back(std::move(item));
  }
}

void DomainReader::read_catalogue(const json& j, Domain& d) {
  if (!j.contains("catalogue")) {
    for (const auto& item : d.items) d.catalogue.push_back(item.id);
    return;
  }
  const json& list = j["catalogue"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    auto id = list[i].get<std::string>();
    require_known(items_, id, Ptr{"/catalogue"} / i, "item");
    if (contains(d.catalogue, id)) fail(Ptr{"/catalogue"} / i, "item '" + id + "' is listed twice");
    d.catalogue.push_back(std::move(id));
  }
}

void DomainReader::read_robot(const json& j, Domain& d) {
  const Ptr p{"/robot"};
  const json& arms = j.at("arms");
  for (std::size_t i = 0; i < arms.size(); ++i) {
    auto arm = arms[i].get<std::string>();
    if (contains(d.robot.arms, arm)) fail(p / "arms" / i, "arm '" + arm + "' is listed twice");
    d.robot.arms.push_back(std::move(arm));
  }
  d.robot.home = j.at("home").get<std::string>();
  require_known(locations_, d.robot.home, p / "home", "location");
  if (j.contains("handover")) {
    const json& h = j.at("handover");
    for (std::size_t i = 0; i < h.size(); ++i) {
      auto place = h[i].get<std::string>();
      require_known(locations_, place, p / "handover" / i, "location");
      if (contains(d.robot.handover, place))
        fail(p / "handover" / i, "'" + place + "' is listed twice");
      d.robot.handover.push_back(std::move(place));
    }
  }
}

}  // namespace situate::domain_reading
