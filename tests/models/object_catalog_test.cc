#include "oms/models/object_catalog.h"

#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::models {
namespace {

using ::testing::HasSubstr;

TEST(ObjectCatalog, HoldsTheThesisObjectsWithTable42Values) {
  ASSERT_EQ(BuiltinCatalog().size(), 3u);
  const BoxParams ice = *FindCatalogObject("ice-tea");
  EXPECT_EQ(ice.dimensions_m, Eigen::Vector3d(0.09, 0.09, 0.23));
  EXPECT_DOUBLE_EQ(ice.mass_kg, 0.419);
  EXPECT_DOUBLE_EQ(ice.mu_table.mu_static, 0.298);
  EXPECT_DOUBLE_EQ(ice.mu_table.mu_kinetic, 0.269);
  EXPECT_DOUBLE_EQ(ice.mu_finger.mu_static, 0.693);
  EXPECT_DOUBLE_EQ(ice.mu_finger.mu_kinetic, 0.567);
  const BoxParams coffee = *FindCatalogObject("coffee");
  EXPECT_EQ(coffee.dimensions_m, Eigen::Vector3d(0.062, 0.093, 0.18));
  EXPECT_DOUBLE_EQ(coffee.mass_kg, 0.510);
  EXPECT_DOUBLE_EQ(coffee.mu_table.mu_kinetic, 0.240);
  EXPECT_DOUBLE_EQ(coffee.mu_finger.mu_static, 0.885);
  const BoxParams cereal = *FindCatalogObject("cereal");
  EXPECT_EQ(cereal.dimensions_m, Eigen::Vector3d(0.052, 0.192, 0.26));
  EXPECT_DOUBLE_EQ(cereal.mass_kg, 0.241);
  EXPECT_DOUBLE_EQ(cereal.mu_table.mu_static, 0.343);
  EXPECT_DOUBLE_EQ(cereal.mu_finger.mu_kinetic, 0.660);
  EXPECT_DOUBLE_EQ(cereal.weight_N(), 0.241 * 9.81);
}

TEST(ObjectCatalog, ResolvesNamesAndFilesAndRejectsTheRest) {
  EXPECT_EQ(ResolveObject("coffee").name, "coffee");
  EXPECT_EQ(ResolveObject(std::string(OMS_SOURCE_DIR) + "/examples/objects/book.yaml").name, "book");
  EXPECT_FALSE(FindCatalogObject("teapot").has_value());
  try {
    ResolveObject("teapot");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown object 'teapot'"));
    EXPECT_THAT(e.what(), HasSubstr("ice-tea, coffee, cereal"));
  }
}

}  // namespace
}  // namespace oms::models
