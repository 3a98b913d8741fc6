// Tension closure by the convex approach (§4.3.3) on the thesis' worked
// examples; property tests against an LP oracle live in tests/host.
#include "cdra/core/tension_closure.h"

#include <gtest/gtest.h>

namespace cdra::core {
namespace {

StructureMatrix<double> Columns(std::initializer_list<Vec3<double>> cols) {
  StructureMatrix<double> a(3, static_cast<int>(cols.size()));
  int i = 0;
  for (const auto& c : cols) a.col(i++) = c;
  return a;
}

TEST(TensionClosure, PrecheckDropsZeroAndDuplicateColumns) {
  const Vec3<double> x = Vec3<double>::UnitX(), y = Vec3<double>::UnitY(),
                     z = Vec3<double>::UnitZ();
  const Vec3<double> d = -(x + y + z);
  EXPECT_TRUE(IsTensionClosed(Columns({x, y, z, d})));
  // A zero column and a duplicate change nothing (prechecks 1 and 2).
  EXPECT_TRUE(
      IsTensionClosed(Columns({x, Vec3<double>::Zero(), y, 2 * y, z, d})));
  // Only three distinct directions left: fewer than n + 1 (precheck 3).
  EXPECT_EQ(TensionClosure(Columns({x, y, 3 * y, z})),
            ClosureVerdict::kTooFewCables);
  // Antiparallel pairs are kept but skipped; {x, -x, y, z} cannot pull -y.
  EXPECT_EQ(TensionClosure(Columns({x, -x, y, z})),
            ClosureVerdict::kSupportingHyperplane);
  // {x, -x, y, -y, z, -z} is closed although every pair of a kind is skipped.
  EXPECT_TRUE(IsTensionClosed(Columns({x, -x, y, -y, z, -z})));
  // All columns in one plane: rank 2 (4.4).
  EXPECT_EQ(TensionClosure(Columns({x, y, -x, -y})),
            ClosureVerdict::kRankDeficient);
}

TEST(TensionClosure, OneDofIsASignCheck) {
  StructureMatrix<double> a(1, 2);
  a << -82.19, 82.19;  // §4.3.5(a), pose I
  EXPECT_TRUE(IsTensionClosed(a));
  a << -10.85, -44.72;  // pose II
  EXPECT_EQ(TensionClosure(a), ClosureVerdict::kSupportingHyperplane);
  a << 0.0, 5.0;
  EXPECT_EQ(TensionClosure(a), ClosureVerdict::kTooFewCables);
}

}  // namespace
}  // namespace cdra::core
