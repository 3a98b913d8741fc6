#include "cdra/app/cable_loop.h"

#include <gtest/gtest.h>

#include <random>

#include "test_parameters.h"

namespace cdra::app {
namespace {

using core::CableVector;
using testing::FactoryParameters;

CableVector<float> V(std::initializer_list<float> x) {
  CableVector<float> v(static_cast<int>(x.size()));
  int i = 0;
  for (float e : x) v(i++) = e;
  return v;
}

CableProjector NoNullSpace(int m) { return CableProjector::Zero(m, m); }

// The elbow's factory parameters with the gains the hand computations below
// use (position kp 5, ki 0, kd 0.1; tension kp 1, ki 10), not whatever the
// EDS defaults are.
Parameters HandGains(uint8_t node = testing::kElbow) {
  Parameters p = FactoryParameters(node);
  p.loop = {5.0f, 0.0f, 0.1f, 1.0f, 10.0f};
  return p;
}

// Unclipped, the loop is T = T_ff + kp e + kd (w_ref - w).
TEST(CableLoop, UnclippedItIsAPdWithRateFeedForward) {
  const Parameters p = HandGains();  // kp 5, kd 0.1
  CableLoop loop(p);
  // Cable 0: 2 mm too long, paying out at 10 mm/s, reference still.
  // Cable 1: 1 mm too short, reference winding in at 20 mm/s.
  const CableLoopOutput out = loop.Position(
      V({102.0f, 49.0f}), V({10.0f, 0.0f}), V({100.0f, 50.0f}),
      V({0.0f, -20.0f}), V({30.0f, 30.0f}), NoNullSpace(2), 1e-3f);
  EXPECT_NEAR(out.tension(0), 30.0f + 5.0f * 2.0f + 0.1f * 10.0f, 1e-4f);
  EXPECT_NEAR(out.tension(1), 30.0f - 5.0f * 1.0f + 0.1f * 20.0f, 1e-4f);
  EXPECT_FALSE(out.speed_limited);
  EXPECT_FALSE(out.tension_limited);
}

TEST(CableLoop, TensionsAreClippedToTheirBounds) {
  const Parameters p = HandGains();
  CableLoop loop(p);
  // 50 mm too long: 250 N of P term; 10 mm too short: -50 N.
  const CableLoopOutput out =
      loop.Position(V({150.0f, 40.0f}), V({0.0f, 0.0f}), V({100.0f, 50.0f}),
                    V({0.0f, 0.0f}), V({30.0f, 30.0f}), NoNullSpace(2), 1e-3f);
  EXPECT_FLOAT_EQ(out.tension(0), p.CommandMaxTension());   // 200 N
  EXPECT_FLOAT_EQ(out.tension(1), p.limits.min_tension_n);  // 5 N
  EXPECT_TRUE(out.tension_limited);
  EXPECT_FALSE(out.speed_limited);
  // A feed-forward outside the bounds is clipped too.
  const CableLoopOutput ff = loop.Position(
      V({100.0f, 50.0f}), V({0.0f, 0.0f}), V({100.0f, 50.0f}), V({0.0f, 0.0f}),
      V({1000.0f, -5.0f}), NoNullSpace(2), 1e-3f);
  EXPECT_FLOAT_EQ(ff.tension(0), p.CommandMaxTension());
  EXPECT_FLOAT_EQ(ff.tension(1), p.limits.min_tension_n);
}

// The speed governor: at v_max the position error may not drive the drum
// faster; the damping then brakes it.
TEST(CableLoop, TheSpoolingSpeedIsGoverned) {
  const Parameters p = HandGains();
  CableLoop loop(p);
  const float vmax = p.actuation.max_speed_mm_s;
  const float kd = p.loop.position_kd;
  // Cable 0: 20 mm too long (100 N of P term) and already winding in at
  // v_max. Cable 1: 20 mm too short, paying out at v_max.
  const CableLoopOutput out = loop.Position(
      V({120.0f, 30.0f}), V({-vmax, vmax}), V({100.0f, 50.0f}), V({0.0f, 0.0f}),
      V({100.0f, 100.0f}), NoNullSpace(2), 1e-3f);
  EXPECT_TRUE(out.speed_limited);
  EXPECT_NEAR(out.tension(0), 100.0f - kd * vmax, 1e-3f);  // no push
  EXPECT_NEAR(out.tension(1), 100.0f + kd * vmax, 1e-3f);
  // Below v_max the push acts.
  const CableLoopOutput slower = loop.Position(
      V({120.0f, 30.0f}), V({-0.5f * vmax, 0.5f * vmax}), V({100.0f, 50.0f}),
      V({0.0f, 0.0f}), V({100.0f, 100.0f}), NoNullSpace(2), 1e-3f);
  EXPECT_FALSE(slower.speed_limited);
  EXPECT_NEAR(slower.tension(0), 100.0f + 100.0f - 0.5f * kd * vmax, 1e-3f);
}

TEST(CableLoop, TheIntegralWorksOnlyOnTheMotionPart) {
  Parameters p = HandGains();
  p.loop.position_ki = 10.0f;
  // A null space along (1, 1)/sqrt 2: an error of +1 mm on both cables is
  // pure stretch and is not integrated; (+1, -1) is motion and is.
  CableProjector n(2, 2);
  n << 0.5f, 0.5f, 0.5f, 0.5f;
  CableLoop stretch(p), motion(p);
  CableLoopOutput a, b;
  for (int k = 0; k < 1000; ++k) {
    a = stretch.Position(V({101.0f, 101.0f}), V({0, 0}), V({100.0f, 100.0f}),
                         V({0, 0}), V({30.0f, 30.0f}), n, 1e-3f);
    b = motion.Position(V({101.0f, 99.0f}), V({0, 0}), V({100.0f, 100.0f}),
                        V({0, 0}), V({30.0f, 30.0f}), n, 1e-3f);
  }
  EXPECT_NEAR(a.tension(0), 35.0f, 1e-3f);                 // P only
  EXPECT_NEAR(b.tension(0), 35.0f + 10.0f * 1.0f, 0.05f);  // + ki * 1 mm s
  EXPECT_NEAR(b.tension(1), 25.0f - 10.0f * 1.0f, 0.05f);
  motion.Reset();
  b = motion.Position(V({101.0f, 99.0f}), V({0, 0}), V({100.0f, 100.0f}),
                      V({0, 0}), V({30.0f, 30.0f}), n, 1e-3f);
  EXPECT_NEAR(b.tension(0), 35.0f, 0.05f);
}

TEST(CableLoop, TheIntegralDoesNotWindUpAgainstAClip) {
  Parameters p = HandGains();
  p.loop.position_ki = 10.0f;
  CableLoop loop(p);
  // 50 mm too long for 10 s: clipped all along.
  for (int k = 0; k < 10000; ++k) {
    loop.Position(V({150.0f, 50.0f}), V({0, 0}), V({100.0f, 50.0f}), V({0, 0}),
                  V({30.0f, 30.0f}), NoNullSpace(2), 1e-3f);
  }
  // Back on target: without wind-up the tension returns to the
  // feed-forward at once.
  const CableLoopOutput out =
      loop.Position(V({100.0f, 50.0f}), V({0, 0}), V({100.0f, 50.0f}),
                    V({0, 0}), V({30.0f, 30.0f}), NoNullSpace(2), 1e-3f);
  EXPECT_NEAR(out.tension(0), 30.0f, 1e-3f);
}

// 0x2086: the reference's cable acceleration goes through the drive's
// inertia, M = J (belt / r)^2 = 1e-5 (4 / 0.01)^2 = 1.6 kg at the cable: a
// cable whose winding accelerates (l_ddot < 0) gets M |l_ddot| more, one
// whose winding decelerates less; a Reset or an inertia of 0 drops it.
TEST(CableLoop, TheReferenceAccelerationIsFedThroughTheDriveInertia) {
  Parameters p = HandGains();
  p.feedforward.drive_inertia_kg_m2 = 1e-5f;
  ASSERT_EQ(Validate(p), ParamError::kOk);
  ASSERT_FLOAT_EQ(p.actuation.belt_ratio, 4.0f);
  ASSERT_FLOAT_EQ(p.actuation.drum_radius_mm, 10.0f);
  CableLoop loop(p);
  const CableVector<float> still = V({0.0f, 0.0f});
  const CableVector<float> ref = V({100.0f, 50.0f});
  const CableVector<float> ff = V({30.0f, 30.0f});
  loop.set_reference_acceleration(V({-1000.0f, 2000.0f}));  // mm/s^2
  CableLoopOutput out =
      loop.Position(ref, still, ref, still, ff, NoNullSpace(2), 1e-3f);
  EXPECT_NEAR(out.tension(0), 30.0f + 1.6f, 1e-4f);
  EXPECT_NEAR(out.tension(1), 30.0f - 3.2f, 1e-4f);
  loop.Reset();
  out = loop.Position(ref, still, ref, still, ff, NoNullSpace(2), 1e-3f);
  EXPECT_NEAR(out.tension(0), 30.0f, 1e-4f);
  p.feedforward.drive_inertia_kg_m2 = 0.0f;
  CableLoop none(p);
  none.set_reference_acceleration(V({-1000.0f, 2000.0f}));
  out = none.Position(ref, still, ref, still, ff, NoNullSpace(2), 1e-3f);
  EXPECT_NEAR(out.tension(1), 30.0f, 1e-4f);
}

// 0x2084: the output moves by at most slew * dt per step from the last
// one, toward what the PID asks; the first step after a Reset is not
// limited; a slewed step counts as a clip (no wind-up, tension_limited).
TEST(CableLoop, TheSlewLimitBoundsTheOutputsRate) {
  Parameters p = HandGains();               // kp 5
  p.output.tension_slew_n_per_s = 1000.0f;  // 1 N per 1 ms step
  ASSERT_EQ(Validate(p), ParamError::kOk);
  CableLoop loop(p);
  const float dt = 1e-3f;
  const CableVector<float> still = V({0.0f, 0.0f});
  const CableVector<float> ff = V({30.0f, 30.0f});
  const CableVector<float> ref = V({100.0f, 50.0f});
  CableLoopOutput out =
      loop.Position(ref, still, ref, still, ff, NoNullSpace(2), dt);
  EXPECT_NEAR(out.tension(0), 30.0f, 1e-4f);
  // Cable 0 suddenly 4 mm too long: the PID asks 30 + 20 N at once.
  const CableVector<float> long0 = V({104.0f, 50.0f});
  for (int k = 1; k <= 5; ++k) {
    out = loop.Position(long0, still, ref, still, ff, NoNullSpace(2), dt);
    EXPECT_NEAR(out.tension(0), 30.0f + static_cast<float>(k), 1e-3f) << k;
    EXPECT_NEAR(out.tension(1), 30.0f, 1e-4f);
    EXPECT_TRUE(out.tension_limited);
  }
  // The clip held the integrator: back at the reference, the output returns
  // toward the feed-forward, 1 N per step, and settles on it.
  for (int k = 0; k < 10; ++k) {
    out = loop.Position(ref, still, ref, still, ff, NoNullSpace(2), dt);
  }
  EXPECT_NEAR(out.tension(0), 30.0f, 1e-3f);
  EXPECT_FALSE(out.tension_limited);
  // After a Reset the first step jumps.
  loop.Reset();
  out = loop.Position(long0, still, ref, still, ff, NoNullSpace(2), dt);
  EXPECT_NEAR(out.tension(0), 50.0f, 1e-3f);
  // 0, the default, is no limit.
  CableLoop free(HandGains());
  free.Position(ref, still, ref, still, ff, NoNullSpace(2), dt);
  out = free.Position(long0, still, ref, still, ff, NoNullSpace(2), dt);
  EXPECT_NEAR(out.tension(0), 50.0f, 1e-2f);
}

TEST(CableLoop, TheTensionLoopIsAPiWithDamping) {
  const Parameters p = HandGains();  // kp_t 1, ki_t 10
  CableLoop loop(p);
  const CableLoopOutput out = loop.Tension(V({40.0f, 60.0f}), V({0.0f, 5.0f}),
                                           V({50.0f, 50.0f}), 1e-3f);
  // err = +10: 50 + 10 (+ ki * 10 * 1 ms after this step's integration).
  EXPECT_NEAR(out.tension(0), 60.0f, 1e-4f);
  // err = -10, paying out at 5 mm/s: 50 - 10 + kd * 5.
  EXPECT_NEAR(out.tension(1), 40.0f + 0.5f, 1e-4f);
  // The integral acts on the next step.
  const CableLoopOutput next = loop.Tension(V({40.0f, 60.0f}), V({0.0f, 0.0f}),
                                            V({50.0f, 50.0f}), 1e-3f);
  EXPECT_NEAR(next.tension(0), 60.0f + 10.0f * 10.0f * 1e-3f, 1e-4f);
}

// Property: for any measurement, reference and feed-forward, no command
// leaves [T_min, T_max], in either loop.
TEST(CableLoop, NoCommandEverLeavesTheTensionBounds) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Parameters p = HandGains(testing::kShoulder);
  p.loop.position_ki = 50.0f;
  p.loop.tension_ki = 50.0f;
  CableLoop loop(p);
  const float lo = p.limits.min_tension_n;
  const float hi = p.CommandMaxTension();
  for (int k = 0; k < 20000; ++k) {
    CableVector<float> l(6), r(6), lr(6), rr(6), ff(6), t(6);
    for (int i = 0; i < 6; ++i) {
      l(i) = 150.0f + 100.0f * u(rng);
      r(i) = 2000.0f * u(rng);
      lr(i) = 150.0f + 100.0f * u(rng);
      rr(i) = 500.0f * u(rng);
      ff(i) = 400.0f * u(rng);
      t(i) = 400.0f * u(rng);
    }
    const CableLoopOutput a =
        loop.Position(l, r, lr, rr, ff, NoNullSpace(6), 1e-3f);
    const CableLoopOutput b = loop.Tension(t, r, ff, 1e-3f);
    for (int i = 0; i < 6; ++i) {
      ASSERT_GE(a.tension(i), lo);
      ASSERT_LE(a.tension(i), hi);
      ASSERT_GE(b.tension(i), lo);
      ASSERT_LE(b.tension(i), hi);
    }
  }
}

}  // namespace
}  // namespace cdra::app
