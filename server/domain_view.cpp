#include "server/domain_view.hpp"

namespace situate::server {

using nlohmann::json;

std::string human_label(std::string_view id) {
  std::string out;
  out.reserve(id.size());
  for (const char c : id) {
    if (c == '_' || c == '-') {
      if (!out.empty() && out.back() != ' ') out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z')
    out[0] = static_cast<char>(out[0] - 'a' + 'A');
  return out;
}

json domain_view(const Domain& domain) {
  const auto item_json = [](const Item& it) {
    return json{{"id", it.id}, {"category", it.category}, {"label", human_label(it.id)}};
  };
  json places = json::array();
  for (const auto& l : domain.locations)
    places.push_back({{"id", l.id}, {"position", {l.position.x(), l.position.y()}}});
  json categories = json::array();
  for (const auto& c : domain.categories)
    categories.push_back({{"id", c.id}, {"place", c.location}});
  json items = json::array();
  for (const auto& it : domain.items) items.push_back(item_json(it));
  json catalogue = json::array();
  for (const auto& id : domain.catalogue) {
    // The domain file's reader checks every catalogue entry is an item.
    if (const Item* it = domain.item(id)) catalogue.push_back(item_json(*it));
  }
  return {{"name", domain.name},
          {"description", domain.description},
          {"home", domain.robot.home},
          {"arms", domain.robot.arms},
          {"handover", domain.robot.handover},
          {"places", std::move(places)},
          {"categories", std::move(categories)},
          {"items", std::move(items)},
          {"catalogue", std::move(catalogue)}};
}

}  // namespace situate::server
