// Module self-calibration, our default method (module_calibration.h), on
// the thesis's simulation (§6.3.4): errors uniform within +-10 mm,
// noise-free lengths, then with length noise against the Cramer-Rao bound.
#include "cdra/calibration/module_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "module_testing.h"

namespace cdra::calibration {
namespace {

using testing::Data;
using testing::HomeLengths;
using testing::Nominal;
using testing::Simulate;

double MaxPointError(const core::ModuleGeometry<double>& a,
                     const core::ModuleGeometry<double>& b) {
  return std::max((a.base - b.base).cwiseAbs().maxCoeff(),
                  (a.platform - b.platform).cwiseAbs().maxCoeff());
}

// The true offsets c_i = l_home,nominal - |p_i - b_i|_true (model (1) at R =
// I).
Eigen::VectorXd TrueOffsets(const core::ModuleGeometry<double>& nominal,
                            const core::ModuleGeometry<double>& truth) {
  return HomeLengths(nominal) - HomeLengths(truth);
}

struct Case {
  core::ModuleIndex module;
  int poses;
  int parameters;  // global unknowns
  int rank;        // their rank: parameters - gauge
  int recovered;   // of 10 seeds, at least (docs/calibration.md)
};

class NoiseFree : public ::testing::TestWithParam<Case> {};

// Ten seeds of the thesis's simulation. Where the fit recovers the truth it
// does so to rounding; where it does not, it ends with a residual that says
// so (a local minimum, or the elbow's flat valley), never silently.
TEST_P(NoiseFree, RecoversTenMillimetreErrorsExactlyInTheGauge) {
  const Case c = GetParam();
  const core::ModuleGeometry<double> nominal = Nominal(c.module);
  int recovered = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Data data = Simulate(nominal, 10.0, c.poses, seed);
    ModuleCalibrationOptions options;
    options.max_iterations = 500;
    const ModuleCalibrationResult r = CalibrateModule(
        nominal, HomeLengths(nominal), data.rows, false, options);
    EXPECT_GT(r.initial_rms_residual_mm, 0.5);
    EXPECT_EQ(r.identifiability.parameters, c.parameters);
    const double point_error =
        MaxPointError(r.geometry, InGauge(nominal, data.truth));
    const double offset_error =
        (r.length_offsets - TrueOffsets(nominal, data.truth))
            .cwiseAbs()
            .maxCoeff();
    if (r.rms_residual_mm < 1e-9) {
      EXPECT_LT(point_error, 1e-6) << "seed " << seed;
      EXPECT_LT(offset_error, 1e-6) << "seed " << seed;
      EXPECT_EQ(r.identifiability.rank, c.rank) << "seed " << seed;
      ++recovered;
    } else {
      EXPECT_GT(r.rms_residual_mm, 1e-7) << "seed " << seed;
    }
  }
  EXPECT_GE(recovered, c.recovered);
}

INSTANTIATE_TEST_SUITE_P(
    Modules, NoiseFree,
    ::testing::Values(
        // 6 base points, 3 shared platform points, 6 offsets; gauge 3.
        Case{core::kShoulder, 15, 6 * 3 + 3 * 3 + 6, 30, 9},
        Case{core::kWrist, 15, 6 * 3 + 3 * 3 + 6, 30, 7},
        // 2 planar base and platform points, 2 offsets; gauge 1 per cable.
        Case{core::kElbow, 20, 2 * 2 + 2 * 2 + 2, 8, 5}));

TEST(ModuleCalibration, TheElbowsRadiiMayBeExchanged) {
  // module_gauge.h: each elbow cable's lengths are symmetric in |b| and |p|.
  const core::ModuleGeometry<double> g = Nominal(core::kElbow);
  core::ModuleGeometry<double> other = g;
  ExchangeRadii(&other, 0);
  ExchangeRadii(&other, 1);
  for (double alpha = 0.0; alpha < 2.4; alpha += 0.3) {
    const core::Mat3<double> r = core::Ry(alpha);
    EXPECT_NEAR((core::CableLengths(g, r) - core::CableLengths(other, r))
                    .cwiseAbs()
                    .maxCoeff(),
                0.0, 1e-9);
  }
}

TEST(ModuleCalibration, TheHomeRowMayBeGiven) {
  const core::ModuleGeometry<double> nominal = Nominal(core::kShoulder);
  Data data = Simulate(nominal, 10.0, 15, 7);
  data.rows.insert(data.rows.begin(), HomeLengths(nominal));
  const ModuleCalibrationResult r =
      CalibrateModule(nominal, HomeLengths(nominal), data.rows, true);
  EXPECT_EQ(r.rotations.size(), data.rows.size());
  EXPECT_TRUE(r.rotations[0].isIdentity(1e-12));
  EXPECT_LT(MaxPointError(r.geometry, InGauge(nominal, data.truth)), 1e-6);
}

TEST(ModuleCalibration, TheNullDirectionsAreTheGaugeRotation) {
  // The shoulder's three null directions are the infinitesimal rotations of
  // every point together (module_gauge.h); offsets do not move.
  const core::ModuleGeometry<double> nominal = Nominal(core::kShoulder);
  const Data data = Simulate(nominal, 10.0, 15, 3);
  const ModuleCalibrationResult r =
      CalibrateModule(nominal, HomeLengths(nominal), data.rows, false);
  const Eigen::MatrixXd& n = r.identifiability.null_directions;
  ASSERT_EQ(n.cols(), 3);
  int blocks = 0;
  const std::vector<int> block = internal::PlatformBlocks(nominal, &blocks);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(r.values.size());
    const core::Vec3<double> e = core::Vec3<double>::Unit(axis);
    for (int i = 0; i < 6; ++i) {
      w.segment<3>(3 * i) = e.cross(r.geometry.base.col(i));
    }
    for (int i = 0; i < 6; ++i) {
      w.segment<3>(18 + 3 * block[i]) = e.cross(r.geometry.platform.col(i));
    }
    w.normalize();
    const Eigen::VectorXd in_span = n * (n.transpose() * w);
    EXPECT_NEAR((in_span - w).norm(), 0.0, 1e-6) << "axis " << axis;
  }
}

TEST(ModuleCalibration, DrumScalesAreRecoveredUpToTheScaleGauge) {
  // With per-cable drum scales the lengths fix them only up to one common
  // scale (module_gauge.h); the platform distances fix that scale.
  const core::ModuleGeometry<double> nominal = Nominal(core::kShoulder);
  const Data clean = Simulate(nominal, 10.0, 25, 11);
  const Eigen::VectorXd g_true =
      (Eigen::VectorXd(6) << 1.01, 0.995, 1.003, 0.99, 1.007, 0.998).finished();
  std::vector<core::CableVector<double>> rows = clean.rows;
  const core::CableVector<double> home = HomeLengths(nominal);
  for (auto& row : rows) {  // the encoders count 1/g of the true change
    row = home + (row - home).cwiseQuotient(g_true);
  }
  ModuleCalibrationOptions options;
  options.estimate_drum_scale = true;
  const core::ModuleGeometry<double> truth = InGauge(nominal, clean.truth);
  auto distance = [&](int a, int b) {
    return PlatformDistance{
        a, b, (truth.platform.col(a) - truth.platform.col(b)).norm(), 1e-3};
  };
  options.platform_distances = {distance(0, 1), distance(1, 3), distance(3, 0)};
  const ModuleCalibrationResult r =
      CalibrateModule(nominal, home, rows, false, options);
  EXPECT_LT(r.rms_residual_mm, 1e-9);
  EXPECT_LT(MaxPointError(r.geometry, truth), 1e-6);
  EXPECT_LT((r.drum_scales.cwiseInverse() - g_true).cwiseAbs().maxCoeff(),
            1e-9);
  // The lengths leave six directions: the three rotations, the common
  // scale, and two more that the three platform distances also fix (their
  // analysis is open: docs/calibration.md).
  EXPECT_EQ(r.identifiability.rank, r.identifiability.parameters - 6)
      << r.identifiability.singular_values.transpose();
}

}  // namespace
}  // namespace cdra::calibration
