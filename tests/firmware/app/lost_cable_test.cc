// The lost-cable check (lost_cable.h): a cable low for the lost-cable
// persistence and wound in past its reference by the travel is lost; a
// slack cable that is not wound in is not (it stays tension_low's); and the
// module without a cable is A with that column dropped (thesis 4.1, 4.3.3).
#include "cdra/app/lost_cable.h"

#include <gtest/gtest.h>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/tension_closure.h"
#include "cdra/core/tension_distribution.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using testing::FactoryParameters;

using core::CableVector;
constexpr float kDt = 0.001f;

struct Cables {
  explicit Cables(int m)
      : tension(CableVector<float>::Constant(m, 24.5f)),
        following(CableVector<float>::Zero(m)) {}
  CableVector<float> tension;
  CableVector<float> following;
};

// Defaults: T_min 5 N, low below 2.5 N; 10 ms; 1 mm.
TEST(LostCable, ACableLowAndWoundInPastItsReferenceIsLostAfterThePersistence) {
  LostCableDetector d(FactoryParameters(testing::kShoulder));
  Cables c(6);
  c.tension(2) = 0.0f;
  c.following(2) = -1.5f;
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(d.Update(c.tension, c.following, 0, true, kDt), 0);
    EXPECT_EQ(d.winding(), 1u << 2);
  }
  EXPECT_EQ(d.Update(c.tension, c.following, 0, true, kDt), 1u << 2);
  EXPECT_FLOAT_EQ(d.travel_mm(2), 1.5f);
  // Once lost it is not judged again.
  EXPECT_EQ(d.Update(c.tension, c.following, 1u << 2, true, kDt), 0);
  EXPECT_EQ(d.winding(), 0);
}

TEST(LostCable, ASlackCableNotWoundInIsNotLost) {
  LostCableDetector d(FactoryParameters(testing::kShoulder));
  Cables c(6);
  c.tension(0) = 0.0f;
  c.following(0) = 2.0f;  // paid out: longer than its reference
  c.tension(1) = 0.0f;
  c.following(1) = -0.5f;  // wound in, but less than the travel
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(d.Update(c.tension, c.following, 0, true, kDt), 0);
  }
  EXPECT_EQ(d.winding(), 1u << 1);
}

TEST(LostCable, ATautCableWoundInIsNotLostNorUnarmedOnes) {
  LostCableDetector d(FactoryParameters(testing::kShoulder));
  Cables c(6);
  c.following(0) = -3.0f;  // taut: a following error, not a loss
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(d.Update(c.tension, c.following, 0, true, kDt), 0);
  }
  c.tension(0) = 0.0f;
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(d.Update(c.tension, c.following, 0, false, kDt), 0);
  }
}

TEST(LostCable, ADroppedColumnIsTheModuleWithoutThatCable) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  const core::ModuleGeometry<float> g = ModuleGeometryOf(p);
  core::StructureMatrix<float> A = core::Structure(
      g, core::ComputeCables(g, core::Mat3<float>::Identity().eval()));
  DropCables(1u << 0, &A);
  EXPECT_EQ(A.col(0).norm(), 0.0f);
  EXPECT_TRUE(core::IsTensionClosed(A));
  // The optimum over A with the zero column: the lost cable at the lower
  // level, the rest exert D = 0 by themselves.
  const core::TensionSolution<float> t = core::MinimumNormTensions(
      A, core::WrenchVector<float>(core::WrenchVector<float>::Zero(3)), 24.5f,
      200.0f);
  ASSERT_EQ(t.status, core::TensionStatus::kOptimal);
  EXPECT_FLOAT_EQ(t.tensions(0), 24.5f);
  EXPECT_LT((A * t.tensions).norm(), 1e-2f);
  // The geometry of the remaining five.
  const core::ModuleGeometry<float> r = RemainingGeometry(g, 1u << 0);
  ASSERT_EQ(r.cables(), 5);
  EXPECT_EQ(r.base.col(0), g.base.col(1));
  const CableVector<float> v = RemainingValues(
      (CableVector<float>(6) << 1, 2, 3, 4, 5, 6).finished(), 1u << 0);
  EXPECT_EQ(v(0), 2.0f);
  EXPECT_EQ(v.size(), 5);
}

TEST(LostCable, TheElbowWithoutACableHasNoClosure) {
  const Parameters p = FactoryParameters(testing::kElbow);
  const core::ModuleGeometry<float> g = ModuleGeometryOf(p);
  core::StructureMatrix<float> A = core::Structure(
      g, core::ComputeCables(g, core::Mat3<float>::Identity().eval()));
  EXPECT_TRUE(core::IsTensionClosed(A));
  DropCables(1u << 1, &A);
  EXPECT_FALSE(core::IsTensionClosed(A));
}

}  // namespace
}  // namespace cdra::app
