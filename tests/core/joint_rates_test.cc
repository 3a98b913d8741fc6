// The joint-space velocity and acceleration maps (§3.2.2-3.3.3: 3.21-3.22
// with 3.31 and 3.33) against central differences of the cable lengths
// along q(t) = q0 + q1 t + q2 t^2 / 2, for every module of the prototype,
// in double and float; and through ceres::Jet, the derivative of the rate
// map with respect to t is the acceleration map.
#include "cdra/core/joint_rates.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "cdra/core/jet_support.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::core {
namespace {

struct Motion {
  JointVector<double> q0, q1, q2;
};

Motion MotionOf(const ModuleGeometry<double>& g) {
  Motion m;
  const int n = g.dof();
  m.q0.resize(n);
  m.q1.resize(n);
  m.q2.resize(n);
  if (n == 1) {
    m.q0 << 0.6;
    m.q1 << -0.9;
    m.q2 << 2.5;
  } else {
    m.q0 << 0.7, 0.45, -0.2;
    m.q1 << 0.8, -0.6, 0.5;
    m.q2 << -1.5, 2.0, 3.0;
  }
  return m;
}

template <typename T>
JointVector<T> At(const Motion& m, double t) {
  return (m.q0 + m.q1 * t + m.q2 * (t * t / 2)).cast<T>();
}

CableVector<double> LengthsAt(const ModuleGeometry<double>& g, const Motion& m,
                              double t) {
  return CableLengths(g, ModuleRotation(g, At<double>(m, t)));
}

class JointRates : public ::testing::TestWithParam<int> {
 protected:
  ModuleGeometry<double> g_ =
      generated::PrototypeArm<double>().module[GetParam()];
  Motion m_ = MotionOf(g_);
  double t_ = 0.1;
};

TEST_P(JointRates, RatesAreTheDerivativeOfTheLengths) {
  const double h = 1e-5;
  const CableVector<double> fd =
      (LengthsAt(g_, m_, t_ + h) - LengthsAt(g_, m_, t_ - h)) / (2 * h);
  const JointVector<double> q = At<double>(m_, t_);
  const JointVector<double> qd = m_.q1 + m_.q2 * t_;
  const CableVector<double> l_dot =
      JointCableRates(g_, ComputeCables(g_, ModuleRotation(g_, q)), q, qd);
  ASSERT_EQ(l_dot.size(), g_.cables());
  EXPECT_GT(l_dot.cwiseAbs().maxCoeff(), 1.0);  // mm/s: a real motion
  for (int i = 0; i < g_.cables(); ++i) EXPECT_NEAR(l_dot(i), fd(i), 1e-5);
}

TEST_P(JointRates, AccelerationsAreTheSecondDerivativeOfTheLengths) {
  const double h = 1e-4;
  const CableVector<double> fd =
      (LengthsAt(g_, m_, t_ + h) + LengthsAt(g_, m_, t_ - h) -
       2 * LengthsAt(g_, m_, t_)) /
      (h * h);
  const JointVector<double> q = At<double>(m_, t_);
  const JointVector<double> qd = m_.q1 + m_.q2 * t_;
  const CableVector<double> l_ddot = JointCableAccelerations(
      g_, ComputeCables(g_, ModuleRotation(g_, q)), q, qd, m_.q2);
  EXPECT_GT(l_ddot.cwiseAbs().maxCoeff(), 1.0);  // mm/s^2
  for (int i = 0; i < g_.cables(); ++i) EXPECT_NEAR(l_ddot(i), fd(i), 1e-3);
}

TEST_P(JointRates, FloatAgreesWithDouble) {
  const ModuleGeometry<float> gf = g_.Cast<float>();
  const JointVector<double> q = At<double>(m_, t_);
  const JointVector<double> qd = m_.q1 + m_.q2 * t_;
  const JointVector<float> qf = q.cast<float>(), qdf = qd.cast<float>();
  const CableState<float> sf = ComputeCables(gf, ModuleRotation(gf, qf));
  const CableState<double> s = ComputeCables(g_, ModuleRotation(g_, q));
  const CableVector<float> af = JointCableAccelerations(
      gf, sf, qf, qdf, JointVector<float>(m_.q2.cast<float>()));
  const CableVector<double> a = JointCableAccelerations(g_, s, q, qd, m_.q2);
  for (int i = 0; i < g_.cables(); ++i) {
    EXPECT_NEAR(af(i), a(i), 1e-3 * (1.0 + std::abs(a(i))));
  }
}

TEST_P(JointRates, JetDerivativeOfTheRateMapIsTheAccelerationMap) {
  using Jet = ceres::Jet<double, 1>;
  const ModuleGeometry<Jet> gj = g_.Cast<Jet>();
  const Jet t(t_, 0);
  const int n = g_.dof();
  JointVector<Jet> q(n), qd(n);
  for (int k = 0; k < n; ++k) {
    q(k) = m_.q0(k) + m_.q1(k) * t + m_.q2(k) * t * t / 2.0;
    qd(k) = m_.q1(k) + m_.q2(k) * t;
  }
  const CableVector<Jet> l_dot =
      JointCableRates(gj, ComputeCables(gj, ModuleRotation(gj, q)), q, qd);
  const JointVector<double> qv = At<double>(m_, t_);
  const CableVector<double> l_ddot =
      JointCableAccelerations(g_, ComputeCables(g_, ModuleRotation(g_, qv)), qv,
                              JointVector<double>(m_.q1 + m_.q2 * t_), m_.q2);
  for (int i = 0; i < g_.cables(); ++i) {
    EXPECT_NEAR(l_dot(i).v(0), l_ddot(i), 1e-9 * (1.0 + std::abs(l_ddot(i))));
  }
}

INSTANTIATE_TEST_SUITE_P(Modules, JointRates,
                         ::testing::Values(kShoulder, kElbow, kWrist));

}  // namespace
}  // namespace cdra::core
