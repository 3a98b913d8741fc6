#include "cdra/app/pretension.h"

#include <gtest/gtest.h>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/null_space.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using core::CableVector;
using testing::FactoryParameters;

core::Mat3<float> Rot(const core::ModuleGeometry<float>& g,
                      std::initializer_list<float> q) {
  core::JointVector<float> v(static_cast<int>(q.size()));
  int k = 0;
  for (float x : q) v(k++) = x;
  return core::ModuleRotation(g, v);
}

// The feed-forward keeps every cable at its level and adds far less
// wrench than uniform levels would: |A T| / (|A| |T|) under half of theirs
// and under 5 %. (Alternating projections converge linearly; what is left
// the PID carries.)
TEST(Pretension, NearlyBalancedAndAboveTheLevels) {
  struct Case {
    uint8_t node;
    std::initializer_list<float> q;
  };
  const Case cases[] = {
      {testing::kShoulder, {0.5f, 0.6f, 0.3f}},
      {testing::kElbow, {0.8f}},
      {testing::kWrist, {-1.0f, 0.5f, -0.4f}},
      {testing::kShoulder, {0.0f, 0.0f, 0.0f}},
  };
  for (const Case& c : cases) {
    const core::ModuleGeometry<float> g =
        ModuleGeometryOf(FactoryParameters(c.node));
    const core::Mat3<float> R = Rot(g, c.q);
    const CableVector<float> levels =
        CableVector<float>::Constant(g.cables(), 24.5f);
    const CableVector<float> t =
        Pretension(NullProjector(g, R), levels, 200.0f);
    const core::StructureMatrix<float> A =
        core::Structure(g, core::ComputeCables(g, R));
    EXPECT_GE(t.minCoeff(), 24.5f - 1e-4f) << int{c.node};
    EXPECT_LE(t.maxCoeff(), 200.0f);
    const float imbalance = (A * t).norm() / (A.norm() * t.norm());
    const float uniform = (A * levels).norm() / (A.norm() * levels.norm());
    EXPECT_LT(imbalance, 0.05f) << int{c.node};
    EXPECT_LT(imbalance, 0.5f * uniform) << int{c.node};
  }
}

// Two cables, one null vector: the balanced set is exact, t_2 / t_1 =
// |a_1| / |a_2| with the smaller at its level. The prototype elbow at home
// has A = [-62.95, 23.77] (Fig. 3.9 points), so t = (30, 79.45) N.
TEST(Pretension, TheElbowApproachesItsBalancedSet) {
  const core::ModuleGeometry<float> g =
      ModuleGeometryOf(FactoryParameters(testing::kElbow));
  const core::Mat3<float> R = Rot(g, {0.0f});
  const core::StructureMatrix<float> A =
      core::Structure(g, core::ComputeCables(g, R));
  EXPECT_NEAR(A(0, 0), -62.95f, 0.01f);
  EXPECT_NEAR(A(0, 1), 23.77f, 0.01f);
  const CableVector<float> levels = CableVector<float>::Constant(2, 30.0f);
  const CableVector<float> t = Pretension(NullProjector(g, R), levels, 200.0f);
  EXPECT_NEAR(t(0), 30.0f, 1e-3f);
  EXPECT_NEAR(t(1), 30.0f * 62.95f / 23.77f, 0.03f * 79.45f);
  // A low ceiling caps it.
  const CableVector<float> capped =
      Pretension(NullProjector(g, R), levels, 50.0f);
  EXPECT_FLOAT_EQ(capped(1), 50.0f);
}

// N projects onto the null space of A: A N = 0 and N N = N.
TEST(Pretension, TheNullProjectorIsAProjector) {
  const core::ModuleGeometry<float> g =
      ModuleGeometryOf(FactoryParameters(testing::kShoulder));
  const core::Mat3<float> R = Rot(g, {0.2f, 0.4f, -0.3f});
  const CableProjector n = NullProjector(g, R);
  const core::StructureMatrix<float> A =
      core::Structure(g, core::ComputeCables(g, R));
  EXPECT_LT((A * n).cwiseAbs().maxCoeff(), 1e-3f * A.cwiseAbs().maxCoeff());
  EXPECT_TRUE((n * n).isApprox(n, 1e-4f));
  EXPECT_NEAR(n.trace(), 3.0f, 1e-4f);  // m - n = 6 - 3
}

// The feed-forward is continuous in the pose: no jumps to whip the drums.
TEST(Pretension, ContinuousAlongAPath) {
  const core::ModuleGeometry<float> g =
      ModuleGeometryOf(FactoryParameters(testing::kWrist));
  const CableVector<float> levels = CableVector<float>::Constant(6, 24.5f);
  CableVector<float> last =
      Pretension(NullProjector(g, Rot(g, {0, 0, 0})), levels, 200.0f);
  for (int k = 1; k <= 1000; ++k) {
    const float s = 1e-3f * static_cast<float>(k);
    const CableVector<float> t =
        Pretension(NullProjector(g, Rot(g, {-1.0f * s, 0.8f * s, -0.4f * s})),
                   levels, 200.0f);
    ASSERT_LT((t - last).cwiseAbs().maxCoeff(), 1.0f) << k;
    last = t;
  }
}

}  // namespace
}  // namespace cdra::app
