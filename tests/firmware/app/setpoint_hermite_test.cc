// Joint setpoints with joint rates (0x2120): the reference follows cubic
// Hermite segments between SYNCs, and its cable rates and accelerations are
// the module's velocity and acceleration maps (3.21-3.22 with 3.31, 3.33),
// checked here against differences of the reference's own lengths.
#include <gtest/gtest.h>

#include <cmath>

#include "cdra/app/setpoint.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/joint_rates.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using core::CableVector;
using core::JointVector;
using testing::FactoryParameters;

constexpr float kDt = 1e-3f;
constexpr float kPeriod = 0.004f;  // 0x1006
constexpr int kStepsPerSync = 4;

SetpointGenerator Generator(uint8_t node, float joint_rate = 1.0f) {
  const Parameters p = FactoryParameters(node);
  SetpointGenerator::Limits l;
  l.max_cable_speed_mm_s = p.actuation.max_speed_mm_s;
  l.max_joint_rate_rad_s = joint_rate;
  l.interpolation_s = kPeriod;
  return SetpointGenerator(ModuleGeometryOf(p), l);
}

// A smooth joint path sampled by a host at each SYNC: q(t), q_dot(t).
struct Path {
  JointVector<float> a, w;  // q = a sin(w t) per joint (rad, rad/s)
  JointVector<float> Q(float t) const {
    JointVector<float> q(a.size());
    for (int k = 0; k < a.size(); ++k) q(k) = a(k) * std::sin(w(k) * t);
    return q;
  }
  JointVector<float> QDot(float t) const {
    JointVector<float> q(a.size());
    for (int k = 0; k < a.size(); ++k) {
      q(k) = a(k) * w(k) * std::cos(w(k) * t);
    }
    return q;
  }
};

Path ShoulderPath() {
  Path p;
  p.a.resize(3);
  p.w.resize(3);
  p.a << 0.3f, 0.25f, 0.2f;
  p.w << 2.0f, 2.5f, 1.5f;
  return p;
}

// Streams the path at the SYNC rate for `syncs` periods; calls
// check(step) after every 1 ms step.
template <typename F>
void Stream(SetpointGenerator& s, const Path& path, int syncs, bool rates,
            F check) {
  int step = 0;
  for (int k = 1; k <= syncs; ++k) {
    const float t = k * kPeriod;
    int joint = -1;
    const SetpointResult r =
        rates ? s.SetJointTarget(path.Q(t), path.QDot(t), &joint)
              : s.SetJointTarget(path.Q(t), &joint);
    ASSERT_EQ(r, SetpointResult::kAccepted);
    for (int i = 0; i < kStepsPerSync; ++i) {
      s.Step(kDt);
      check(++step);
    }
  }
}

// Each segment ends on its target with the target's rates, so the reference
// passes through every setpoint on time (one SYNC late: the latency of a
// synchronous RPDO) with the host's velocity.
TEST(SetpointHermite, SegmentsEndOnTheTargetWithItsRates) {
  SetpointGenerator s = Generator(testing::kShoulder);
  const Path path = ShoulderPath();
  s.ResetJoints(path.Q(0.0f));
  Stream(s, path, 100, true, [&](int step) {
    if (step % kStepsPerSync != 0) return;
    const float t = (step / kStepsPerSync) * kPeriod;
    EXPECT_LT((s.joints() - path.Q(t)).cwiseAbs().maxCoeff(), 1e-5f);
    EXPECT_LT((s.joint_rates() - path.QDot(t)).cwiseAbs().maxCoeff(), 1e-3f);
  });
}

// Between the SYNCs the reference's rates follow the host's smooth path
// far closer with the rates than the linear approach of a setpoint without
// them, whose rate is constant over each period (off by up to about
// a w^2 T / 2) and jumps at every SYNC.
TEST(SetpointHermite, RatesFollowTheHostPathBetweenSyncs) {
  const Path path = ShoulderPath();
  float worst[2] = {0.0f, 0.0f};
  for (int rates = 0; rates < 2; ++rates) {
    SetpointGenerator s = Generator(testing::kShoulder);
    s.ResetJoints(path.Q(0.0f));
    Stream(s, path, 200, rates == 1, [&](int step) {
      // The first segments start from rest; the path does not.
      if (step <= 2 * kStepsPerSync) return;
      const float t = step * kDt;  // the target of a SYNC is due a period on
      worst[rates] = std::fmax(
          worst[rates], (s.joint_rates() - path.QDot(t)).cwiseAbs().maxCoeff());
    });
  }
  EXPECT_GT(worst[0], 1e-3f);
  EXPECT_LT(worst[1], 0.1f * worst[0]);
}

// The cable rates and accelerations fed forward are the maps of
// core/joint_rates.h at the reference: the rates match central differences
// of the reference's own lengths, the accelerations central differences of
// the rates, over the 1 ms steps of one segment (the Hermite spline is C1:
// its acceleration steps at a SYNC). The path starts at rest, as the
// reference does.
TEST(SetpointHermite, CableRatesAndAccelerationsMatchTheLengths) {
  for (uint8_t node : {testing::kShoulder, testing::kElbow}) {
    SCOPED_TRACE(static_cast<int>(node));
    SetpointGenerator s = Generator(node);
    Path path = ShoulderPath();
    if (node == testing::kElbow) {
      path.a.resize(1);
      path.w.resize(1);
      path.a << 0.4f;
      path.w << 2.0f;
    }
    // q = a (1 - cos w t): at rest at t = 0.
    const JointVector<float> q0 = path.Q(0.0f);
    s.ResetJoints(q0);
    CableVector<float> l[3], rate[3], accel[3];
    float worst_rate = 0.0f, worst_accel = 0.0f;
    float peak_rate = 0.0f, peak_accel = 0.0f;
    for (int k = 1; k <= 200; ++k) {
      const float t = k * kPeriod;
      JointVector<float> q(path.a.size()), v(path.a.size());
      for (int j = 0; j < q.size(); ++j) {
        q(j) = path.a(j) - path.a(j) * std::cos(path.w(j) * t);
        v(j) = path.a(j) * path.w(j) * std::sin(path.w(j) * t);
      }
      int joint = -1;
      ASSERT_EQ(s.SetJointTarget(q, v, &joint), SetpointResult::kAccepted);
      for (int i = 1; i <= kStepsPerSync; ++i) {
        s.Step(kDt);
        for (int h = 0; h < 2; ++h) {
          l[h] = l[h + 1];
          rate[h] = rate[h + 1];
          accel[h] = accel[h + 1];
        }
        l[2] = s.lengths();
        rate[2] = s.rates();
        accel[2] = s.accelerations();
        if (i < 3) continue;  // steps i - 2 .. i all within this segment
        const CableVector<float> fd_rate = (l[2] - l[0]) / (2 * kDt);
        const CableVector<float> fd_accel = (rate[2] - rate[0]) / (2 * kDt);
        worst_rate =
            std::fmax(worst_rate, (fd_rate - rate[1]).cwiseAbs().maxCoeff());
        worst_accel =
            std::fmax(worst_accel, (fd_accel - accel[1]).cwiseAbs().maxCoeff());
        peak_rate = std::fmax(peak_rate, rate[1].cwiseAbs().maxCoeff());
        peak_accel = std::fmax(peak_accel, accel[1].cwiseAbs().maxCoeff());
      }
    }
    EXPECT_GT(peak_rate, 5.0f);    // mm/s: it does move
    EXPECT_GT(peak_accel, 10.0f);  // mm/s^2: and accelerate
    EXPECT_LT(worst_rate, 0.01f * peak_rate);
    EXPECT_LT(worst_accel, 0.01f * peak_accel);
  }
}

// A stream that stops mid-motion: the reference goes on at the last rates
// for at most one period, then comes back to the last target and stops.
TEST(SetpointHermite, AStreamThatStopsEndsOnTheLastTarget) {
  SetpointGenerator s = Generator(testing::kShoulder);
  const Path path = ShoulderPath();
  s.ResetJoints(path.Q(0.0f));
  Stream(s, path, 20, true, [](int) {});
  const JointVector<float> last = path.Q(20 * kPeriod);
  for (int i = 0; i < 200; ++i) s.Step(kDt);
  EXPECT_TRUE(s.at_target());
  EXPECT_LT((s.joints() - last).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(s.accelerations().cwiseAbs().maxCoeff(), 0.0f);
}

// The segment's time slows where the joint-rate limit would be exceeded: a
// far target with rates is reached, never faster than the limit (within
// the 1 % the few passes of the shortening leave).
TEST(SetpointHermite, TheJointRateLimitSlowsTheSegment) {
  SetpointGenerator s = Generator(testing::kShoulder, 0.5f);
  JointVector<float> q0 = JointVector<float>::Zero(3), q1(3), v1(3);
  q1 << 0.0f, 0.2f, 0.0f;
  v1 << 0.0f, 0.0f, 0.0f;
  s.ResetJoints(q0);
  int joint = -1;
  ASSERT_EQ(s.SetJointTarget(q1, v1, &joint), SetpointResult::kAccepted);
  JointVector<float> prev = s.joints();
  int steps = 0;
  while (!s.at_target() && steps < 2000) {
    s.Step(kDt);
    EXPECT_LE((s.joints() - prev).cwiseAbs().maxCoeff(), 0.5f * kDt * 1.01f);
    prev = s.joints();
    ++steps;
  }
  EXPECT_TRUE(s.at_target());
  EXPECT_GE(steps, 400);  // 0.2 rad at <= 0.5 rad/s
  EXPECT_TRUE(s.joints().isApprox(q1));
}

// Untilted (theta = 0: R = Rz(sigma), 3.23) the reference's phi means
// nothing, and the FK reports any: the reference takes the target's phi at
// once, instead of turning it at the joint-rate limit, and only tilts.
TEST(SetpointHermite, AnUntiltedReferenceTakesTheTargetsPhi) {
  for (bool rates : {false, true}) {
    SetpointGenerator s = Generator(testing::kShoulder, 1.0f);
    JointVector<float> q0(3), q1(3), v1 = JointVector<float>::Zero(3);
    q0 << 2.5f, 0.0f, 0.3f;
    q1 << -0.5f, 0.1f, 0.3f;
    s.ResetJoints(q0);
    const CableVector<float> l0 = s.lengths();
    int joint = -1;
    ASSERT_EQ(
        rates ? s.SetJointTarget(q1, v1, &joint) : s.SetJointTarget(q1, &joint),
        SetpointResult::kAccepted);
    s.Step(kDt);
    // The first step moves the cables by no more than a tilt step would.
    EXPECT_LT((s.lengths() - l0).cwiseAbs().maxCoeff(), 0.3f * kDt * 1e3f);
    int steps = 1;
    while (!s.at_target() && steps < 5000) {
      s.Step(kDt);
      ++steps;
    }
    EXPECT_TRUE(s.at_target());
    EXPECT_LE(steps, 110)
        << rates;  // 0.1 rad of tilt at 1 rad/s, not 3 rad of phi
  }
}

// SYNCs that come early or late (a host's thread, up to 2 ms either way):
// the setpoints still count 0x1006 each, so the reference stays within a
// jitter's worth of the host's path, with or without the rates, and the
// rates it feeds forward are the host's, without the bends of the cubic.
TEST(SetpointHermite, JitteredSyncsKeepTheReferenceOnThePath) {
  const Path path = ShoulderPath();
  float worst[2] = {0.0f, 0.0f}, worst_rate[2] = {0.0f, 0.0f};
  for (int rates = 0; rates < 2; ++rates) {
    SetpointGenerator s = Generator(testing::kShoulder);
    s.ResetJoints(path.Q(0.0f));
    const int pattern[] = {4, 5, 3, 4, 6,
                           2, 4, 4, 5, 3};  // 1 ms steps per SYNC
    for (int k = 1; k <= 300; ++k) {
      const float t = k * kPeriod;
      int joint = -1;
      ASSERT_EQ(rates ? s.SetJointTarget(path.Q(t), path.QDot(t), &joint)
                      : s.SetJointTarget(path.Q(t), &joint),
                SetpointResult::kAccepted);
      for (int i = 0; i < pattern[k % 10]; ++i) s.Step(kDt);
      if (k < 10) continue;
      worst[rates] = std::fmax(worst[rates],
                               (s.joints() - path.Q(t)).cwiseAbs().maxCoeff());
      // The cable rates fed forward against the map at the host's rates.
      const core::ModuleGeometry<float> g =
          ModuleGeometryOf(FactoryParameters(testing::kShoulder));
      const JointVector<float> q = s.joints();
      const CableVector<float> host = core::JointCableRates(
          g, core::ComputeCables(g, core::ModuleRotation(g, q)), q,
          JointVector<float>(path.QDot(t)));
      worst_rate[rates] = std::fmax(worst_rate[rates],
                                    (s.rates() - host).cwiseAbs().maxCoeff());
    }
  }
  // 2 ms at up to 0.63 rad/s.
  EXPECT_LT(worst[0], 2e-3f);
  EXPECT_LT(worst[1], 2e-3f);
  // mm/s: the linear approach's rates jump with the jitter, the Hermite
  // segment's follow the host's.
  EXPECT_LT(worst_rate[1], 0.25f * worst_rate[0]);
}

}  // namespace
}  // namespace cdra::app
