// The cables' stretch (thesis 4.11, firmware cable_units.h) against the
// sim's elastic cables, whose stiffness is k'/l0 with the same k' as the
// EDS default: loaded by a moment on the platform, the controller's cable
// lengths are the true path lengths, not the free cable the encoders
// count, so the pose it estimates and holds is the plant's. With the cables
// taken as rigid (k' = 0, the behaviour before 0x2030 sub 6) the same hold
// is off by the stretch. Measured: lengths within 0.002 mm of the true
// paths (0.31 mm rigid), the held pose 0.03 mrad from the target (1.7 mrad
// rigid: 1.6 mm at a tool 900 mm out).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "cdra/core/cable_kinematics.h"
#include "controlled_module.h"

namespace cdra::sim {
namespace {

struct Hold {
  double worst_length_mm = 0.0;   // max |controller's length - true path|
  double least_stretch_mm = 1e9;  // min (true path - free length)
  double estimate_rad = 0.0;      // controller's FK rotation vs the plant's
  double hold_rad = 0.0;          // the plant's rotation vs the target's
};

double Angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// The shoulder held at (phi, theta, sigma) = (0, 0.3, 0) against 3 N m about
// y (about 2.6 kg at the 115 mm of its centre of mass), 4 s.
Hold HoldUnderLoad(float k_prime_n) {
  constexpr int kShoulder = 0;
  app::Parameters p = NodeDefaults(kShoulder);
  p.actuation.cable_stiffness_n = k_prime_n;
  ControlledModule m(kShoulder, p);
  core::JointVector<float> target(3);
  target << 0.0f, 0.3f, 0.0f;
  for (int k = 0; k < 4000; ++k) {
    if (k == ControlledModule::kSendAfterMs) {
      // The load, and its moment fed forward as gravity's is.
      m.plant.SetGravityMoment(Eigen::Vector3d(0.0, 3.0, 0.0));
      core::WrenchVector<float> d = core::WrenchVector<float>::Zero(3);
      d(1) = -3000.0f;  // N mm: what the cables exert, A t = D (4.1)
      m.controller.set_known_moment(d);
    }
    m.Step(target);
  }
  EXPECT_TRUE(m.sent() && m.accepted());
  const ModulePlant& plant = m.plant;
  const app::ModuleController& c = m.controller;
  const core::ModuleGeometry<double>& g = plant.geometry_mm();
  Hold h;
  for (int i = 0; i < plant.cables(); ++i) {
    h.worst_length_mm =
        std::fmax(h.worst_length_mm,
                  std::fabs(c.measurement().length(i) - plant.length_mm(i)));
    h.least_stretch_mm = std::fmin(
        h.least_stretch_mm, plant.length_mm(i) - plant.free_length_mm(i));
  }
  const core::Mat3<double> want =
      core::ModuleRotation(g, core::JointVector<double>(target.cast<double>()));
  h.estimate_rad =
      Angle(c.measurement().rotation.cast<double>(), plant.rotation());
  h.hold_rad = Angle(plant.rotation(), want);
  return h;
}

TEST(CableStretch, TheControllersLengthsAreTheStretchedCables) {
  const Hold h = HoldUnderLoad(5.0e4f);  // the EDS default, the sim's k'
  EXPECT_GT(h.least_stretch_mm, 0.005);  // every cable loaded
  EXPECT_LT(h.worst_length_mm, 0.005);
  EXPECT_LT(h.estimate_rad, 2e-4);
  EXPECT_LT(h.hold_rad, 5e-4);
}

TEST(CableStretch, RigidCablesMissTheStretch) {
  const Hold stretched = HoldUnderLoad(5.0e4f);
  const Hold rigid = HoldUnderLoad(0.0f);
  EXPECT_GT(rigid.worst_length_mm, 0.05);
  EXPECT_GT(rigid.hold_rad, 10.0 * stretched.hold_rad);
}

}  // namespace
}  // namespace cdra::sim
