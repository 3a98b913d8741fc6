#include "cdra/app/low_pass.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cdra::app {
namespace {

using core::CableVector;

constexpr float kDt = 1e-3f;
constexpr float kPi = 3.14159265f;

TEST(CableLowPass, ACutOffOfZeroPassesTheSignalThrough) {
  CableLowPass f(0.0f);
  CableVector<float> x = CableVector<float>::Constant(3, 10.0f);
  EXPECT_EQ(f.Update(x, kDt), x);
  x(1) = 50.0f;
  EXPECT_EQ(f.Update(x, kDt), x);
}

// A step from the first sample: the output follows 1 - exp(-t / tau) with
// tau = 1 / (2 pi fc), for steps of any length (the exact discretisation),
// and starts at the first sample, not at zero.
TEST(CableLowPass, AStepRisesWithTheTimeConstantOfTheCutOff) {
  const float fc = 20.0f;
  const float tau = 1.0f / (2.0f * kPi * fc);
  for (const float dt : {kDt, 5 * kDt}) {
    CableLowPass f(fc);
    EXPECT_EQ(f.Update(CableVector<float>::Constant(2, 5.0f), dt)(0), 5.0f);
    const CableVector<float> step = CableVector<float>::Constant(2, 25.0f);
    float t = 0.0f;
    for (int k = 0; k < 100; ++k) {
      f.Update(step, dt);
      t += dt;
      const float want = 25.0f - 20.0f * std::exp(-t / tau);
      ASSERT_NEAR(f.output()(1), want, 1e-3f) << "dt " << dt << " t " << t;
    }
  }
}

// A dead ADC's NaN reaches the checks downstream for as long as it lasts,
// then the filter starts again from the first good sample: it is not NaN
// for ever (a fault could never be reset).
TEST(CableLowPass, ANonFiniteSamplePassesAndTheFilterRecovers) {
  CableLowPass f(10.0f);
  CableVector<float> x = CableVector<float>::Constant(2, 30.0f);
  f.Update(x, kDt);
  x(0) = std::numeric_limits<float>::quiet_NaN();
  f.Update(x, kDt);
  EXPECT_TRUE(std::isnan(f.output()(0)));
  EXPECT_EQ(f.output()(1), 30.0f);
  x(0) = 40.0f;
  EXPECT_EQ(f.Update(x, kDt)(0), 40.0f);
  x(0) = 0.0f;
  f.Update(x, kDt);
  EXPECT_GT(f.output()(0), 35.0f);  // filtered again
}

TEST(CableLowPass, ResetStartsFromTheNextSample) {
  CableLowPass f(1.0f);
  f.Update(CableVector<float>::Constant(1, 100.0f), kDt);
  f.Reset();
  EXPECT_EQ(f.Update(CableVector<float>::Constant(1, 7.0f), kDt)(0), 7.0f);
}

}  // namespace
}  // namespace cdra::app
