#include "oms/models/object_model.h"

#include <cmath>
#include <fstream>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "oms/models/cylinder_model.h"
#include "oms/models/object_catalog.h"

namespace oms::models {
namespace {

using ::testing::HasSubstr;

TEST(ObjectModel, TheBuiltinMapKnowsTheBoxAndTheCylinder) {
  EXPECT_EQ(AssociationMap::Builtin().Shapes(), (std::vector<std::string>{"box", "cylinder"}));
  EXPECT_EQ(KnownObjectNames(), (std::vector<std::string>{"ice-tea", "coffee", "cereal", "soda-can"}));
  const auto tea = ResolveObjectModel("ice-tea");
  EXPECT_EQ(tea->shape(), "box");
  ASSERT_NE(tea->box(), nullptr);
  EXPECT_DOUBLE_EQ(tea->box()->mass_kg, FindCatalogObject("ice-tea")->mass_kg);
  const auto can = ResolveObjectModel("soda-can");
  EXPECT_EQ(can->shape(), "cylinder");
  EXPECT_EQ(can->box(), nullptr);
  EXPECT_DOUBLE_EQ(can->height_m(), 0.122);
  const auto book = ResolveObjectModel(std::string(OMS_SOURCE_DIR) + "/examples/objects/book.yaml");
  EXPECT_EQ(book->shape(), "box");
  EXPECT_EQ(book->name(), "book");
  const auto jar = ResolveObjectModel(std::string(OMS_SOURCE_DIR) + "/examples/objects/jar.yaml");
  EXPECT_EQ(jar->shape(), "cylinder");
  EXPECT_THAT([] { ResolveObjectModel("milk"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("unknown object 'milk': not in the catalog (ice-tea, coffee, cereal, soda-can)")));
  EXPECT_THAT([] { AssociationMap::Builtin().FromYaml("name: ball\nshape: sphere\n", "ball.yaml"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("ball.yaml: unknown shape 'sphere' (known: box, cylinder)")));
  EXPECT_THROW(AssociationMap::Builtin().FromYaml("[1, 2]", "x.yaml"), std::invalid_argument);
  EXPECT_THROW(AssociationMap::Builtin().FromYaml("name: x\n", "x.yaml"), std::invalid_argument);
}

// a new shape is a class and a registration, nothing in the library changes: here a "puck", a short cylinder under
// another name, registered in a map of the test's own
TEST(ObjectModel, ANewShapeIsAClassAndARegistration) {
  AssociationMap map;
  map.Register("puck", [](std::string_view, std::string_view) -> std::unique_ptr<ObjectModel> {
    CylinderParams p;
    p.name = "puck";
    p.radius_m = 0.038;
    p.height_m = 0.025;
    p.mass_kg = 0.17;
    p.mu_table = {0.2, 0.15};
    p.mu_finger = {0.5, 0.4};
    return std::make_unique<CylinderModel>(p);
  });
  EXPECT_TRUE(map.Knows("puck"));
  EXPECT_FALSE(map.Knows("box"));
  EXPECT_EQ(map.FromYaml("shape: puck\n", "<test>")->name(), "puck");
  EXPECT_THAT([&] { map.Register("puck", [](std::string_view, std::string_view) { return nullptr; }); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("already registered")));
  EXPECT_THROW(map.Register("", [](std::string_view, std::string_view) { return nullptr; }), std::invalid_argument);
  EXPECT_THROW(map.Register("disc", nullptr), std::invalid_argument);
}

// one conformance test over every known model (Crocoddyl's way): the same mechanics, the same invariants
TEST(ObjectModel, EveryModelKeepsTheInvariantsOfTheMechanics) {
  for (const std::string& name : KnownObjectNames()) {
    SCOPED_TRACE(name);
    const auto m = ResolveObjectModel(name);
    const double W = m->mass_kg() * kGravity;
    double mu_static = 0.0, mu_kinetic = 0.0;
    for (const auto& v : m->Parameters()) {
      if (v.name == "mu_table_static") mu_static = v.value;
      if (v.name == "mu_table_kinetic") mu_kinetic = v.value;
      EXPECT_TRUE(std::isfinite(v.value)) << v.name;
    }
    ASSERT_GT(mu_static, 0.0);
    // f_max = μ_k m g; c = m_max / f_max lies between 0 and the farthest support point
    EXPECT_NEAR(m->limit_surface().f_max(), mu_kinetic * W, 1e-12 * W);
    double reach = 0.0;
    for (const auto& v : m->support_O().vertices()) reach = std::max(reach, v.norm());
    EXPECT_GT(m->limit_surface().c(), 0.0);
    EXPECT_LT(m->limit_surface().c(), reach);
    // a gentle low push holds, a strong low push slides, a push high up with a force just below sliding tips
    // unless the object is too squat to tip before it slides
    const Eigen::Vector3d dir(1.0, 0.0, 0.0);
    double back = 0.0;
    for (const auto& v : m->support_O().vertices()) back = std::min(back, v.x());
    const Eigen::Vector3d low(back, 0.0, 0.005);
    EXPECT_EQ(m->topple_slide().Predict(low, 0.5 * mu_static * W * dir).outcome, mechanics::StaticOutcome::kNone);
    EXPECT_EQ(m->topple_slide().Predict(low, 1.2 * mu_static * W * dir).outcome, mechanics::StaticOutcome::kSlide);
    const Eigen::Vector3d high(back, 0.0, 0.98 * m->height_m());
    const double tip = m->topple_slide().CalcToppleForce(high, dir);
    if (tip < 0.99 * mu_static * W) {
      EXPECT_EQ(m->topple_slide().Predict(high, 0.5 * (tip + mu_static * W) * dir).outcome,
                mechanics::StaticOutcome::kTopple);
    }
  }
}

}  // namespace
}  // namespace oms::models
