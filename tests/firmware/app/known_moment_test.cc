// The known moment on the bus (known_moment.h): a controller that receives
// the other modules' TPDO1s (RPDO2, RPDO3) gives its law, and shows in
// 0x2206, the core's D_known (gravity.h) for the seven angles on the bus and
// the payload of 0x2110; what it does when a peer goes stale.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "app_harness.h"
#include "cdra/core/gravity.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::testing {
namespace {

constexpr double kAngleUnit = 1e-4;  // 0x2202, TPDO1: 0.0001 rad

// A TPDO1 as a module sends it: statusword 0x0237, three joint angles.
std::string Tpdo1(int16_t a0, int16_t a1, int16_t a2) {
  char hex[17];
  auto u = [](int16_t x) { return static_cast<uint16_t>(x); };
  std::snprintf(hex, sizeof(hex), "3702%02X%02X%02X%02X%02X%02X", u(a0) & 0xFF,
                u(a0) >> 8, u(a1) & 0xFF, u(a1) >> 8, u(a2) & 0xFF, u(a2) >> 8);
  return hex;
}

// The seven angles in TPDO1 units; the module under test sits at home.
struct BusAngles {
  int16_t shoulder[3] = {0, 0, 0};
  int16_t elbow = 0;
  int16_t wrist[3] = {0, 0, 0};
};

core::GravityMoments<double> CoreMoments(const BusAngles& b, double kg) {
  core::ArmJoints<double> q;
  for (int k = 0; k < 3; ++k) {
    q.shoulder(k) = b.shoulder[k] * kAngleUnit;
    q.wrist(k) = b.wrist[k] * kAngleUnit;
  }
  q.elbow = b.elbow * kAngleUnit;
  return core::KnownMoments(generated::PrototypeArm<double>(), q, kg);
}

class KnownMomentTest : public ::testing::TestWithParam<int> {
 protected:
  // Node n (1 shoulder, 2 elbow, 3 wrist), operational, FK run at home.
  void SetUp() override {
    h_ = std::make_unique<AppHarness>(static_cast<uint8_t>(GetParam()));
    h_->Boot();
    h_->Run(20);
    // Off by default (cdra.eds): a module cannot know that it is in an arm.
    EXPECT_EQ(h_->Read(0x2111, 0), 0u);
    EXPECT_EQ(h_->Set<uint8_t>(0x2111, 0, 1), 0u);
  }
  int Module() const { return GetParam() - 1; }
  // The other modules' TPDO1s with the angles of `b`.
  void SendPeers(const BusAngles& b, int skip_node = 0) {
    if (GetParam() != 1 && skip_node != 1) {
      h_->Receive(0x181, Tpdo1(b.shoulder[0], b.shoulder[1], b.shoulder[2]));
    }
    if (GetParam() != 2 && skip_node != 2) {
      h_->Receive(0x182, Tpdo1(b.elbow, 0, 0));
    }
    if (GetParam() != 3 && skip_node != 3) {
      h_->Receive(0x183, Tpdo1(b.wrist[0], b.wrist[1], b.wrist[2]));
    }
    h_->Run(1);
  }
  // Within float rounding of the largest component.
  void ExpectMoment(const core::WrenchVector<double>& d) {
    const double tol = 1e-5 * (1.0 + d.norm());
    for (int k = 0; k < 3; ++k) {
      const double want = k < d.size() ? d(k) : 0.0;
      EXPECT_NEAR(h_->ReadFloat(0x2206, static_cast<uint8_t>(k + 1)), want, tol)
          << "component " << k;
    }
    const core::WrenchVector<float>& law = h_->app->controller().known_moment();
    ASSERT_EQ(law.size(), d.size());
    for (int k = 0; k < d.size(); ++k) {
      EXPECT_NEAR(law(k), d(k), tol);
    }
  }
  uint8_t Status() { return static_cast<uint8_t>(h_->Read(0x2207, 0)); }

  std::unique_ptr<AppHarness> h_;
  // A bent arm: every module away from home, except the one under test.
  BusAngles Bent() const {
    BusAngles b;
    if (Module() != core::kShoulder) {
      b.shoulder[0] = 4000, b.shoulder[1] = 9000, b.shoulder[2] = -2000;
    }
    if (Module() != core::kElbow) b.elbow = 7000;
    if (Module() != core::kWrist) {
      b.wrist[0] = -6000, b.wrist[1] = 5000, b.wrist[2] = 3000;
    }
    return b;
  }
};

TEST_P(KnownMomentTest, PeerRpdosListenToTheOtherModulesFromTheRoster) {
  const uint32_t peers[3][2] = {{0x182, 0x183}, {0x181, 0x183}, {0x181, 0x182}};
  EXPECT_EQ(h_->Read(0x1401, 1), peers[Module()][0]);
  EXPECT_EQ(h_->Read(0x1402, 1), peers[Module()][1]);
}

TEST_P(KnownMomentTest, EqualsTheCoresForTheAnglesOnTheBus) {
  ASSERT_EQ(h_->Set<float>(0x2110, 0, 2.0f), 0u);  // 2 kg payload
  const BusAngles b = Bent();
  SendPeers(b);
  h_->Sync();
  const core::GravityMoments<double> want = CoreMoments(b, 2.0);
  ASSERT_GT(want.d[Module()].norm(), 100.0);  // a case that can fail
  ExpectMoment(want.d[Module()]);
  EXPECT_EQ(Status(), app::kCompensationApplied);
}

TEST_P(KnownMomentTest, ZeroUntilEveryAngleIsKnownAndWhenSwitchedOff) {
  h_->Sync();
  EXPECT_EQ(Status(), app::kPeer1Stale | app::kPeer2Stale);
  ExpectMoment(core::WrenchVector<double>::Zero(Module() == 1 ? 1 : 3));
  ASSERT_EQ(h_->Set<uint8_t>(0x2111, 0, 0), 0u);
  SendPeers(Bent());
  h_->Sync();
  EXPECT_EQ(Status(), 0);
  ExpectMoment(core::WrenchVector<double>::Zero(Module() == 1 ? 1 : 3));
}

TEST_P(KnownMomentTest, AStalePeerHoldsTheLastMoment) {
  ASSERT_EQ(h_->Set<float>(0x2110, 0, 1.0f), 0u);
  const BusAngles b = Bent();
  SendPeers(b);
  h_->Sync();
  const core::WrenchVector<double> held = CoreMoments(b, 1.0).d[Module()];
  // The first peer (lowest other node id) falls silent past 0x2114 (100 ms);
  // the other goes on, the payload changes: the moment stays the last one.
  const int silent = GetParam() == 1 ? 2 : 1;
  for (int i = 0; i < 15; ++i) {
    SendPeers(b, silent);
    h_->Sync();
    h_->Run(8);
  }
  ASSERT_EQ(h_->Set<float>(0x2110, 0, 5.0f), 0u);
  h_->Sync();
  EXPECT_EQ(Status(), app::kPeer1Stale | app::kMomentHeld);
  ExpectMoment(held);
  // Back on the bus: the new payload's moment at once.
  SendPeers(b);
  h_->Sync();
  EXPECT_EQ(Status(), app::kCompensationApplied);
  ExpectMoment(CoreMoments(b, 5.0).d[Module()]);
}

std::string ModuleName(const ::testing::TestParamInfo<int>& i) {
  static const char* const kNames[] = {"shoulder", "elbow", "wrist"};
  return kNames[i.param - 1];
}

INSTANTIATE_TEST_SUITE_P(Modules, KnownMomentTest, ::testing::Values(1, 2, 3),
                         ModuleName);

}  // namespace
}  // namespace cdra::testing
