#include "cdra/app/rate_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cdra::app {
namespace {

using core::CableVector;

// A cable spooling at a constant 100 mm/s, sampled at 1 kHz with one-count
// quantisation (0.003927 mm): the estimate settles on 100 mm/s, with the
// quantisation's 4 mm/s steps filtered down.
TEST(RateEstimator, SettlesOnAConstantRate) {
  RateEstimator r(100.0f);
  const float count = 0.0039270f;
  CableVector<float> l = CableVector<float>::Constant(1, 200.0f);
  r.Reset(l);
  float worst_late = 0.0f;
  for (int k = 1; k <= 1000; ++k) {
    const float exact = 200.0f + 0.1f * static_cast<float>(k);  // mm, 1 ms
    l(0) = std::round(exact / count) * count;
    r.Update(l, 1e-3f);
    if (k > 100)
      worst_late = std::fmax(worst_late, std::fabs(r.rate()(0) - 100.0f));
  }
  EXPECT_LT(worst_late, 2.0f);
}

// A step in the rate shows with the filter's time constant, 1 / (2 pi fc).
TEST(RateEstimator, FollowsWithItsTimeConstant) {
  RateEstimator r(100.0f);
  CableVector<float> l = CableVector<float>::Zero(2);
  r.Reset(l);
  const int tau_steps =
      static_cast<int>(std::lround(1.0 / (2 * M_PI * 100.0) / 1e-3));
  for (int k = 1; k <= tau_steps; ++k) {
    l(0) = 0.05f * static_cast<float>(k);  // 50 mm/s from now on
    r.Update(l, 1e-3f);
  }
  // After about one time constant (2 steps), 1 - 1/e of the way there.
  EXPECT_GT(r.rate()(0), 0.5f * 50.0f);
  EXPECT_LT(r.rate()(0), 0.95f * 50.0f);
  EXPECT_FLOAT_EQ(r.rate()(1), 0.0f);
  // Stable for a step much longer than the time constant.
  l(0) += 1.0f;
  r.Update(l, 1.0f);
  EXPECT_NEAR(r.rate()(0), 1.0f, 1e-3f);
}

}  // namespace
}  // namespace cdra::app
