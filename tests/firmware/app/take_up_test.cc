#include "cdra/app/take_up.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_parameters.h"

namespace cdra::app {
namespace {

using core::CableVector;

constexpr float kDt = 1e-3f;
constexpr float kMin = 5.0f;  // T_min, 0x2060 sub 1

// The EDS defaults of 0x2083.
TakeUpParams Defaults() {
  return testing::FactoryParameters(testing::kElbow).take_up;
}

int StepsToFinish(TakeUp* t, const CableVector<float>& tension,
                  const CableVector<float>& rate, int limit) {
  for (int k = 1; k <= limit; ++k) {
    if (t->Step(tension, rate, kMin, kDt)) return k;
  }
  return -1;
}

TEST(TakeUp, EndsOnceEveryCableIsTautAndAtRestForTheHoldTime) {
  TakeUp t(Defaults());
  EXPECT_FALSE(t.Step(CableVector<float>::Constant(3, 20.0f),
                      CableVector<float>::Zero(3), kMin, kDt))
      << "not started";
  t.Start();
  const int hold = static_cast<int>(std::lround(Defaults().hold_s / kDt));
  EXPECT_EQ(StepsToFinish(&t, CableVector<float>::Constant(3, 20.0f),
                          CableVector<float>::Zero(3), 1000),
            hold);
  EXPECT_FALSE(t.active());
}

TEST(TakeUp, ASlackMovingOrUnreadableCableKeepsItGoing) {
  const float taut = Defaults().taut_fraction * kMin;
  CableVector<float> tension = CableVector<float>::Constant(3, 20.0f);
  CableVector<float> rate = CableVector<float>::Zero(3);
  struct Bad {
    float tension;
    float rate;
  };
  for (const Bad& b :
       {Bad{0.99f * taut, 0.0f}, Bad{20.0f, 1.1f * Defaults().rest_mm_s},
        Bad{20.0f, -1.1f * Defaults().rest_mm_s},
        Bad{std::numeric_limits<float>::quiet_NaN(), 0.0f}}) {
    TakeUp t(Defaults());
    t.Start();
    tension(1) = b.tension;
    rate(1) = b.rate;
    EXPECT_EQ(StepsToFinish(&t, tension, rate, 1000), -1)
        << b.tension << " N " << b.rate << " mm/s";
    EXPECT_TRUE(t.active());
  }
}

TEST(TakeUp, ADipRestartsTheHold) {
  TakeUp t(Defaults());
  t.Start();
  const CableVector<float> rest = CableVector<float>::Zero(2);
  const CableVector<float> taut = CableVector<float>::Constant(2, 20.0f);
  const int hold = static_cast<int>(std::lround(Defaults().hold_s / kDt));
  for (int k = 0; k < hold - 1; ++k)
    ASSERT_FALSE(t.Step(taut, rest, kMin, kDt));
  EXPECT_FALSE(t.Step(CableVector<float>::Zero(2), rest, kMin, kDt));
  EXPECT_EQ(StepsToFinish(&t, taut, rest, 1000), hold);
}

}  // namespace
}  // namespace cdra::app
