// The domain as the pages read it (GET /api/v1/domain): labels from ids, the catalogue as the
// domain lists it, nothing of the paper's supermarket assumed.
#include "server/domain_view.hpp"

#include <gtest/gtest.h>

namespace situate::server {
namespace {

using nlohmann::json;

TEST(HumanLabel, SeparatorsBecomeSpacesAndTheFirstLetterACapital) {
  EXPECT_EQ(human_label("tomato_soup"), "Tomato soup");
  EXPECT_EQ(human_label("soda"), "Soda");
  EXPECT_EQ(human_label("item3"), "Item3");
  EXPECT_EQ(human_label("shelf-2"), "Shelf 2");
  EXPECT_EQ(human_label("oat__milk_"), "Oat milk");
  EXPECT_EQ(human_label("_x"), "X");
  EXPECT_EQ(human_label(""), "");
}

TEST(DomainView, ACornerShopWithAShorterCatalogue) {
  Domain d;
  d.name = "corner-shop";
  d.description = "two tins and a broom";
  d.locations = {{"till", Eigen::Vector2d(0.0, 0.0)}, {"aisle_a", Eigen::Vector2d(1.5, -2.0)}};
  d.categories = {{"tins", "aisle_a"}, {"tools", "till"}};
  d.items = {{"tomato_soup", "tins", {}}, {"baked_beans", "tins", {}}, {"broom", "tools", {}}};
  d.catalogue = {"baked_beans", "tomato_soup"};  // the broom is not for sale
  d.robot = {{"left"}, "till", {}};
  const json v = domain_view(d);
  EXPECT_EQ(v["name"], "corner-shop");
  EXPECT_EQ(v["description"], "two tins and a broom");
  EXPECT_EQ(v["home"], "till");
  EXPECT_EQ(v["arms"], json({"left"}));
  EXPECT_EQ(v["places"],
            json::parse(
                R"([{"id":"till","position":[0.0,0.0]},{"id":"aisle_a","position":[1.5,-2.0]}])"));
  EXPECT_EQ(v["categories"],
            json::parse(R"([{"id":"tins","place":"aisle_a"},{"id":"tools","place":"till"}])"));
  ASSERT_EQ(v["items"].size(), 3u);
  EXPECT_EQ(v["items"][2], json({{"id", "broom"}, {"category", "tools"}, {"label", "Broom"}}));
  EXPECT_EQ(v["catalogue"],
            json::parse(R"([{"id":"baked_beans","category":"tins","label":"Baked beans"},
                                             {"id":"tomato_soup","category":"tins","label":"Tomato soup"}])"));
}

TEST(DomainView, AnEmptyCatalogueIsAnEmptyList) {
  Domain d;
  d.items = {{"broom", "tools", {}}};
  const json v = domain_view(d);
  EXPECT_TRUE(v["catalogue"].is_array());
  EXPECT_TRUE(v["catalogue"].empty());
  EXPECT_TRUE(v["places"].is_array());
}

}  // namespace
}  // namespace situate::server
