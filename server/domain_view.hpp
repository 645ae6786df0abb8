#pragma once
// The running domain as the pages need it (GET /api/v1/domain): its places, categories and
// items with human labels, and the catalogue customers may order from. Nothing in the pages
// names a place or an item; they read it here.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "inference/domain.hpp"

namespace situate::server {

// A person's label for an id: separators become spaces, the first letter a capital
// ("tomato_soup" -> "Tomato soup", "shelf-2" -> "Shelf 2"). Ids are lower-case names.
std::string human_label(std::string_view id);

// {name, description, home, arms, places: [{id, position: [x, y]}], categories: [{id, place}],
//  items: [{id, category, label}], catalogue: [{id, category, label}]}, in the domain's order.
nlohmann::json domain_view(const Domain& domain);

}  // namespace situate::server
