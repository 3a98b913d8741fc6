// Homing (homing.h): CiA 402 homing mode 6, method -1, over the CAN port
// against a plant whose platform is held in its home pose (the homing
// clamps, §5.2.5a), and the home tensions themselves.
#include "cdra/app/homing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "app_harness.h"
#include "cdra/core/cable_kinematics.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using testing::AppHarness;

constexpr uint32_t kSave = 0x65766173;  // "save"
constexpr uint32_t kAbortInvalidValue = 0x06090030;
constexpr uint16_t kHomeCounts = 0x2090;
constexpr uint16_t kHomeStatus = 0x2091;
constexpr uint16_t kHomingResult = 0x2092;
constexpr uint16_t kHomeCableLength = 0x2016;

// A shoulder in its clamps, whose cable 1 drum turned 3 mm while the power
// was off: the counts at power-on, taken as the home, are 3 mm off for it.
struct ClampedShoulder {
  ClampedShoulder() : p(testing::FactoryParameters(testing::kShoulder)) {
    testing::CablePlant::Config clamped;
    clamped.locked_platform = true;
    h.plant = std::make_unique<testing::CablePlant>(p, clamped);
    h.plant->PayOut(0, 3.0);
    h.plant->Write(&h.encoders, &h.sensors);
    h.Boot();
  }
  // Homing mode, enabled, bit 4 raised; runs until the homing is over (or
  // `max_ms`).
  void Home(uint32_t max_ms = 10000) {
    EXPECT_EQ(h.Set<int8_t>(0x6060, 0, kHomingModeOfOperation), 0u);
    h.Enable();
    h.Controlword(0x1F);
    for (uint32_t t = 0; t < max_ms && h.app->homing().in_progress(); t += 10) {
      h.Run(10);
    }
  }
  float LengthError(int i) const {
    return h.app->controller().measurement().length(i) -
           p.geometry.home_length_mm[i];
  }

  AppHarness h{testing::kShoulder};
  Parameters p;
};

TEST(HomeTensions, BalanceAtHomeOrPressTheElbowIntoItsStop) {
  for (uint8_t node : {testing::kShoulder, testing::kElbow, testing::kWrist}) {
    AppHarness h(node);
    h.Boot();
    const ModuleController& c = h.app->controller();
    const core::CableVector<float> t = Homing::HomeTensions(c);
    const core::ModuleGeometry<float>& g = c.geometry();
    const core::Mat3<float> home = core::Mat3<float>::Identity();
    const core::JointVector<float> moment =
        core::Structure(g, core::ComputeCables(g, home)) * t;  // (4.1)
    const float want =
        node == testing::kElbow ? Homing::kHardStopMomentNmm : 0.0f;
    for (int k = 0; k < moment.size(); ++k) {
      EXPECT_NEAR(moment(k), k == 0 ? want : 0.0f, 0.05f) << int{node};
    }
    for (int i = 0; i < t.size(); ++i) {
      EXPECT_GE(t(i), c.parameters().distribution.lower_level_n - 0.01f);
    }
  }
}

TEST(Homing, ZeroesEveryEncoderWhereTheCablesHaveTheirHomeLengths) {
  ClampedShoulder s;
  AppHarness& h = s.h;
  EXPECT_EQ(h.Read(kHomeStatus, 0), 0u);
  int32_t boot[kMaxCables] = {};  // the counts at power-on
  for (int i = 0; i < s.p.cables(); ++i) {
    boot[i] = h.app->controller().home_counts(i);
  }
  s.Home();
  EXPECT_EQ(h.Read(kHomingResult, 1),
            static_cast<uint32_t>(HomingState::kAttained));
  const uint16_t sw = h.Statusword();
  EXPECT_TRUE(sw & kSwHomingAttained);
  EXPECT_FALSE(sw & kSwHomingError);
  EXPECT_TRUE(sw & kSwTargetReached);
  EXPECT_EQ(static_cast<int8_t>(h.Read(0x6061, 0)), kHomingModeOfOperation);
  EXPECT_EQ(h.Read(kHomeStatus, 0), 1u);
  const float residual = h.ReadFloat(kHomingResult, 2);
  EXPECT_GE(residual, 0.0f);
  EXPECT_LT(residual, 0.05f);
  for (int i = 0; i < s.p.cables(); ++i) {
    // The count that is home now, where the taut cable's length is the
    // home length: the encoder's count at the end of the homing, within
    // the settle band.
    const auto home = static_cast<int32_t>(h.Read(kHomeCounts, i + 1));
    EXPECT_EQ(home, h.app->controller().home_counts(i));
    EXPECT_NEAR(s.LengthError(i), 0.0f, Homing::kSettleBandMm) << i;
  }
  // The slack cable's home moved from its power-on count by the 3 mm wound
  // in and its stretch in the plant, the others' by that stretch only; less,
  // for each, the stretch the controller expects of its home length under
  // the home tension, l - l / (1 + T/k') (4.11, cable_units.h): the zero is
  // that of the free cable.
  const CableUnits& units = h.app->controller().units();
  const float mm_per_count = units.LengthMm(0, 1, 0.0f);
  const double k_n_per_mm =
      testing::CablePlant::Config{}.cable_stiffness * 1e-3;
  for (int i = 0; i < s.p.cables(); ++i) {
    const float moved =
        (h.app->controller().home_counts(i) - boot[i]) * mm_per_count;
    const double t = h.plant->Tensions()(i);
    const float home = s.p.geometry.home_length_mm[i];
    const double expected = home - units.FreeMm(home, static_cast<float>(t));
    EXPECT_GT(expected, 0.01) << i;
    EXPECT_NEAR(moved, (i == 0 ? 3.0 : 0.0) + t / k_n_per_mm - expected, 0.02)
        << i;
  }
}

TEST(Homing, TheStoredHomeIsTheHomeAfterAPowerCycle) {
  ClampedShoulder s;
  AppHarness& h = s.h;
  s.Home();
  ASSERT_EQ(h.Read(kHomeStatus, 0), 1u);
  int32_t stored[kMaxCables] = {};
  for (int i = 0; i < s.p.cables(); ++i) {
    stored[i] = static_cast<int32_t>(h.Read(kHomeCounts, i + 1));
  }
  EXPECT_EQ(h.Set<uint32_t>(0x1010, 3, kSave), 0u);
  // Power off and on again with the taut cables where they are: the counts
  // at power-on are not taken as the home, the stored ones are.
  h.PowerOn();
  EXPECT_EQ(h.Read(kHomeStatus, 0), 1u);
  for (int i = 0; i < s.p.cables(); ++i) {
    EXPECT_EQ(h.app->controller().home_counts(i), stored[i]) << i;
    EXPECT_NEAR(s.LengthError(i), 0.0f, Homing::kSettleBandMm) << i;
  }
  // Without the stored home the slack cable's 3 mm would be back: a fresh
  // board with the same encoders but a blank store.
  AppHarness blank(testing::kShoulder);
  std::memcpy(blank.encoders.counts, h.encoders.counts,
              sizeof(h.encoders.counts));
  blank.Boot();
  EXPECT_EQ(blank.Read(kHomeStatus, 0), 0u);
  EXPECT_EQ(blank.app->controller().home_counts(0), h.encoders.counts[0]);
}

TEST(Homing, RefusesLengthsThatDoNotFitTheGeometryAndKeepsTheOldHome) {
  ClampedShoulder s;
  AppHarness& h = s.h;
  const float bad = s.p.geometry.home_length_mm[0] + 5.0f;
  EXPECT_EQ(h.Set<float>(kHomeCableLength, 1, bad), 0u);
  int32_t before[kMaxCables] = {};
  for (int i = 0; i < s.p.cables(); ++i) {
    before[i] = h.app->controller().home_counts(i);
  }
  s.Home();
  EXPECT_EQ(h.Read(kHomingResult, 1),
            static_cast<uint32_t>(HomingState::kRefused));
  EXPECT_GT(h.ReadFloat(kHomingResult, 2),
            s.p.limits.fk_residual_mm);  // the 5 mm show
  const uint16_t sw = h.Statusword();
  EXPECT_FALSE(sw & kSwHomingAttained);
  EXPECT_TRUE(sw & kSwHomingError);
  EXPECT_TRUE(sw & kSwTargetReached);
  EXPECT_EQ(h.Read(kHomeStatus, 0), 0u);
  for (int i = 0; i < s.p.cables(); ++i) {
    EXPECT_EQ(h.app->controller().home_counts(i), before[i]) << i;
  }
}

TEST(Homing, AModuleOutOfItsClampsTravelsTooFarAndGetsNoHome) {
  AppHarness h(testing::kShoulder);
  const Parameters p = testing::FactoryParameters(testing::kShoulder);
  h.plant = std::make_unique<testing::CablePlant>(
      p, testing::CablePlant::Config{});  // free: no clamps
  h.plant->PayOut(0, 3.0);                // the kick that topples it
  h.plant->Write(&h.encoders, &h.sensors);
  h.Boot();
  EXPECT_EQ(h.Set<int8_t>(0x6060, 0, kHomingModeOfOperation), 0u);
  h.Enable();
  h.Controlword(0x1F);
  for (int t = 0; t < 10000 && h.app->homing().in_progress(); t += 10) {
    h.Run(10);
  }
  EXPECT_EQ(h.Read(kHomingResult, 1),
            static_cast<uint32_t>(HomingState::kTooFar));
  EXPECT_TRUE(h.Statusword() & kSwHomingError);
  EXPECT_EQ(h.Read(kHomeStatus, 0), 0u);
}

TEST(Homing, AModuleThatNeverComesToRestGetsNoHome) {
  AppHarness h(testing::kShoulder);  // the ideal board: sensors echo motors
  h.Boot();
  EXPECT_EQ(h.Set<int8_t>(0x6060, 0, kHomingModeOfOperation), 0u);
  h.Enable();
  h.Controlword(0x1F);
  // Cable 1 keeps moving by 20 counts (0.08 mm, over the settle band) to and
  // fro: never at rest, never far.
  const int32_t c = h.encoders.counts[0];
  int ms = 0;
  for (; ms < 25000 && h.app->homing().in_progress(); ms += 10) {
    h.encoders.counts[0] = c + ((ms / 10) % 2 == 0 ? 20 : 0);
    h.Run(10);
  }
  EXPECT_EQ(h.Read(kHomingResult, 1),
            static_cast<uint32_t>(HomingState::kNotSettled));
  EXPECT_NEAR(ms * 1e-3f, Homing::kTimeoutS, 0.05f);
  EXPECT_TRUE(h.Statusword() & kSwHomingError);
  EXPECT_EQ(h.Read(kHomeStatus, 0), 0u);
}

TEST(Homing, ClearingBit4InterruptsItWithoutAHome) {
  ClampedShoulder s;
  AppHarness& h = s.h;
  EXPECT_EQ(h.Set<int8_t>(0x6060, 0, kHomingModeOfOperation), 0u);
  h.Enable();
  h.Controlword(0x1F);
  h.Run(100);
  EXPECT_EQ(h.Read(kHomingResult, 1),
            static_cast<uint32_t>(HomingState::kInProgress));
  EXPECT_FALSE(h.Statusword() & kSwTargetReached);  // in progress
  h.Controlword(0x0F);
  EXPECT_EQ(h.Read(kHomingResult, 1),
            static_cast<uint32_t>(HomingState::kInterrupted));
  EXPECT_TRUE(h.Statusword() & kSwTargetReached);
  h.Run(2000);
  EXPECT_EQ(h.Read(kHomeStatus, 0), 0u);
}

TEST(Homing, OnlyInHomingModeAndOperationEnabled) {
  ClampedShoulder s;
  AppHarness& h = s.h;
  h.Enable();  // mode -1
  h.Controlword(0x1F);
  h.Run(100);
  EXPECT_EQ(h.Read(kHomingResult, 1),
            static_cast<uint32_t>(HomingState::kNone));
  EXPECT_FALSE(h.Statusword() & (kSwHomingAttained | kSwHomingError));
}

TEST(Homing, ModesZeroToFiveAreRefused) {
  AppHarness h(1);
  h.Boot();
  for (int8_t mode = 0; mode < kHomingModeOfOperation; ++mode) {
    EXPECT_EQ(h.Set<int8_t>(0x6060, 0, mode), kAbortInvalidValue) << int{mode};
  }
  EXPECT_EQ(h.Set<int8_t>(0x6060, 0, kHomingModeOfOperation), 0u);
  EXPECT_EQ(static_cast<int8_t>(h.Read(0x6061, 0)), kHomingModeOfOperation);
  EXPECT_EQ(h.Set<int8_t>(0x6098, 0, -1), 0u);
  EXPECT_NE(h.Set<int8_t>(0x6098, 0, 35), 0u);  // the one method is -1
}

TEST(Homing, ASavedHomeWrittenBackBySdoIsTheHome) {
  AppHarness h(1);
  h.Boot();
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(h.Set<int32_t>(kHomeCounts, i + 1, 100 * (i + 1)), 0u);
  }
  EXPECT_EQ(h.app->controller().home_counts(0), 0);  // not homed: ignored
  EXPECT_EQ(h.Set<uint8_t>(kHomeStatus, 0, 1), 0u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(h.app->controller().home_counts(i), 100 * (i + 1)) << i;
  }
  h.Enable();
  EXPECT_NE(h.Set<uint8_t>(kHomeStatus, 0, 0), 0u);  // not while driven
}

}  // namespace
}  // namespace cdra::app
