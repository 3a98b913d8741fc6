// The collision check (collision.h): M_ext = D_expected - A t from the
// measured tensions (thesis 4.1), above the threshold for the persistence.
#include "cdra/app/collision.h"

#include <gtest/gtest.h>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/tension_distribution.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using testing::FactoryParameters;

constexpr float kDt = 0.001f;

core::StructureMatrix<float> HomeStructure(const Parameters& p) {
  const core::ModuleGeometry<float> g = ModuleGeometryOf(p);
  return core::Structure(
      g, core::ComputeCables(g, core::Mat3<float>::Identity().eval()));
}

// Tensions that exert D (N mm), from the optimiser.
core::CableVector<float> Exerting(const core::StructureMatrix<float>& A,
                                  const core::WrenchVector<float>& d) {
  return core::MinimumNormTensions(A, d, 24.5f, 200.0f).tensions;
}

TEST(Collision, TheEstimateIsTheUnexpectedMoment) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  CollisionMonitor c(p);
  const core::StructureMatrix<float> A = HomeStructure(p);
  const core::WrenchVector<float> known(core::Vec3<float>(0.0f, 500.0f, 0.0f));
  // The cables balance the known load and an applied 1 N m about x: they
  // exert D = known - applied.
  const core::WrenchVector<float> applied(
      core::Vec3<float>(1000.0f, 0.0f, 0.0f));
  const core::CableVector<float> t = Exerting(A, known - applied);
  EXPECT_FALSE(c.Update(A, t, known, true, kDt));
  EXPECT_NEAR((c.estimate() - applied).norm(), 0.0f, 1.0f);
  EXPECT_NEAR(c.magnitude(), 1000.0f, 1.0f);
}

// Default 2000 N mm for 20 ms; once per excursion.
TEST(Collision, AboveTheThresholdForThePersistenceIsACollision) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  CollisionMonitor c(p);
  const core::StructureMatrix<float> A = HomeStructure(p);
  const core::WrenchVector<float> zero = core::WrenchVector<float>::Zero(3);
  const core::CableVector<float> push =
      Exerting(A, core::Vec3<float>(-2500.0f, 0.0f, 0.0f));
  for (int k = 0; k < 19; ++k) EXPECT_FALSE(c.Update(A, push, zero, true, kDt));
  EXPECT_TRUE(c.Update(A, push, zero, true, kDt));
  EXPECT_TRUE(c.colliding());
  EXPECT_FALSE(c.Update(A, push, zero, true, kDt));  // reported once
  const core::CableVector<float> rest = Exerting(A, zero);
  EXPECT_FALSE(c.Update(A, rest, zero, true, kDt));
  EXPECT_FALSE(c.colliding());
  // Below the threshold, or not armed: none.
  const core::CableVector<float> light =
      Exerting(A, core::Vec3<float>(-1500.0f, 0.0f, 0.0f));
  for (int k = 0; k < 100; ++k)
    EXPECT_FALSE(c.Update(A, light, zero, true, kDt));
  for (int k = 0; k < 100; ++k)
    EXPECT_FALSE(c.Update(A, push, zero, false, kDt));
  EXPECT_EQ(c.magnitude(), 0.0f);
}

}  // namespace
}  // namespace cdra::app
