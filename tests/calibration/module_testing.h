// Synthetic self-calibration data (thesis §6.3.4): a true module that
// differs from the nominal one by uniform errors, random poses within the
// joint limits and the tension-closure workspace, and the lengths its
// controller would report (the nominal home lengths plus the true change
// since the home, docs/calibration.md).
#ifndef CDRA_TESTS_CALIBRATION_MODULE_TESTING_H_
#define CDRA_TESTS_CALIBRATION_MODULE_TESTING_H_

#include <random>
#include <vector>

#include "cdra/calibration/module_calibration.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/tension_closure.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::calibration::testing {

using core::CableVector;
using core::Mat3;
using core::ModuleGeometry;

inline ModuleGeometry<double> Nominal(core::ModuleIndex index) {
  return cdra::generated::PrototypeArm<double>().module[index];
}

// Errors uniform in [-d, d] on every base point and every physical platform
// point (one error for the cables clamped together); the elbow stays planar.
inline ModuleGeometry<double> Perturbed(const ModuleGeometry<double>& nominal,
                                        double d, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-d, d);
  const bool planar = nominal.type == core::JointType::kRevolute;
  auto error = [&] {
    core::Vec3<double> e(u(*rng), u(*rng), u(*rng));
    if (planar) e.y() = 0.0;
    return e;
  };
  ModuleGeometry<double> g = nominal;
  for (int i = 0; i < g.cables(); ++i) g.base.col(i) += error();
  int blocks = 0;
  const std::vector<int> block = internal::PlatformBlocks(nominal, &blocks);
  std::vector<core::Vec3<double>> shift(blocks);
  for (auto& s : shift) s = error();
  for (int i = 0; i < g.cables(); ++i) g.platform.col(i) += shift[block[i]];
  return g;
}

// A random pose within the limits where the true module is tension-closed.
inline Mat3<double> RandomPose(const ModuleGeometry<double>& g,
                               std::mt19937* rng) {
  for (;;) {
    core::JointVector<double> q(g.dof());
    for (int k = 0; k < g.dof(); ++k) {
      std::uniform_real_distribution<double> u(g.limits.lower(k),
                                               g.limits.upper(k));
      q(k) = u(*rng);
    }
    const Mat3<double> r = core::ModuleRotation(g, q);
    if (core::IsTensionClosed(core::Structure(g, core::ComputeCables(g, r))))
      return r;
  }
}

// What the controller of the nominal module reports on the true one.
inline CableVector<double> Reported(const ModuleGeometry<double>& nominal,
                                    const ModuleGeometry<double>& truth,
                                    const Mat3<double>& r) {
  const Mat3<double> home = Mat3<double>::Identity();
  return core::CableLengths(nominal, home) + core::CableLengths(truth, r) -
         core::CableLengths(truth, home);
}

struct Data {
  ModuleGeometry<double> truth;
  std::vector<Mat3<double>> poses;
  std::vector<CableVector<double>> rows;
};

inline Data Simulate(const ModuleGeometry<double>& nominal, double d, int poses,
                     unsigned seed) {
  std::mt19937 rng(seed);
  Data data;
  data.truth = Perturbed(nominal, d, &rng);
  for (int k = 0; k < poses; ++k) {
    data.poses.push_back(RandomPose(data.truth, &rng));
    data.rows.push_back(Reported(nominal, data.truth, data.poses.back()));
  }
  return data;
}

inline CableVector<double> HomeLengths(const ModuleGeometry<double>& g) {
  return core::CableLengths(g, Mat3<double>(Mat3<double>::Identity()));
}

}  // namespace cdra::calibration::testing

#endif  // CDRA_TESTS_CALIBRATION_MODULE_TESTING_H_
