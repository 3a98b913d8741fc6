// Store (0x1010, "save") and restore defaults (0x1011, "load") through the
// application's ParameterPersistence (CiA 301 §7.5.2.13-14).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "cdra/canopen/generated/cdra_od.h"
#include "cdra/canopen/generated/test_od.h"
#include "node_harness.h"

namespace cdra::canopen {
namespace {

using testing::AbortResponse;
using testing::DownloadRequest;
using testing::DownloadResponse;
using testing::NodeHarness;
using testing::UploadRequest;

constexpr char kSave[] = "73617665";  // "save"
constexpr char kLoad[] = "6C6F6164";  // "load"

class StoreRestoreTest : public ::testing::Test {
 protected:
  void SetUp() override { h_.Boot(); }
  void Reset() { h_.Nmt(0x81, 1); }
  NodeHarness<od::Dictionary> h_;
};

TEST_F(StoreRestoreTest, SavedValuesSurviveAReset) {
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1017, 0, "C800")),  // 200 ms
            DownloadResponse(0x1017, 0));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x2030, 3, "00004841")),  // 12.5 mm
            DownloadResponse(0x2030, 3));
  h_.dict.values().cable_length[0] = 500;  // RAM: not stored
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 1, kSave)),
            DownloadResponse(0x1010, 1));
  EXPECT_EQ(h_.store.saved.size(), od::kImageSize);
  Reset();
  EXPECT_EQ(h_.dict.values().producer_heartbeat_time, 200);
  EXPECT_EQ(h_.dict.values().cable_actuation_unit.drum_radius, 12.5f);
  EXPECT_EQ(h_.dict.values().cable_length[0], 0);
  // And a power cycle: a new node over the same store.
  NodeHarness<od::Dictionary> again;
  again.store.saved = h_.store.saved;
  again.Boot();
  EXPECT_EQ(again.dict.values().cable_actuation_unit.drum_radius, 12.5f);
}

TEST_F(StoreRestoreTest, SavingOneAreaKeepsTheOther) {
  h_.dict.values().producer_heartbeat_time = 300;
  h_.dict.values().loop_gains.position_kp = 8.0f;
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 3, kSave)),  // application
            DownloadResponse(0x1010, 3));
  h_.dict.values().loop_gains.position_kp = 9.0f;
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 2, kSave)),  // communication
            DownloadResponse(0x1010, 2));
  Reset();
  EXPECT_EQ(h_.dict.values().producer_heartbeat_time, 300);
  EXPECT_EQ(h_.dict.values().loop_gains.position_kp, 8.0f);
}

TEST_F(StoreRestoreTest, RestoreTakesEffectAtTheNextReset) {
  h_.dict.values().loop_gains.position_kp = 8.0f;
  h_.dict.values().producer_heartbeat_time = 300;
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 1, kSave)),
            DownloadResponse(0x1010, 1));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1011, 3, kLoad)),  // application
            DownloadResponse(0x1011, 3));
  EXPECT_EQ(h_.dict.values().loop_gains.position_kp, 8.0f);  // until reset
  Reset();
  EXPECT_EQ(h_.dict.values().loop_gains.position_kp,
            od::kDefaults.loop_gains.position_kp);
  EXPECT_EQ(h_.dict.values().producer_heartbeat_time, 300);
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1011, 1, kLoad)),
            DownloadResponse(0x1011, 1));
  Reset();
  EXPECT_EQ(h_.dict.values().producer_heartbeat_time, 100);
}

TEST_F(StoreRestoreTest, CommunicationResetLoadsOnlyCommunication) {
  h_.dict.values().loop_gains.position_kp = 8.0f;
  h_.dict.values().producer_heartbeat_time = 300;
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 1, kSave)),
            DownloadResponse(0x1010, 1));
  h_.dict.values().loop_gains.position_kp = 1.0f;
  h_.dict.values().producer_heartbeat_time = 1;
  h_.Nmt(0x82, 1);
  EXPECT_EQ(h_.dict.values().producer_heartbeat_time, 300);
  EXPECT_EQ(h_.dict.values().loop_gains.position_kp, 1.0f);
}

TEST_F(StoreRestoreTest, StoredCobIdsAreValues) {
  h_.BootInto(NmtState::kPreOperational);
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1800, 1, "810100C0")),  // invalid
            DownloadResponse(0x1800, 1));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 2, kSave)),
            DownloadResponse(0x1010, 2));
  Reset();
  EXPECT_EQ(h_.Sdo(UploadRequest(0x1800, 1)), "43001801810100C0");
  h_.Nmt(0x01, 1);
  h_.Receive(0x080, "");
  EXPECT_TRUE(h_.SentWithId(0x181).empty());
}

TEST_F(StoreRestoreTest, AnImageOfAnotherLayoutIsIgnored) {
  h_.dict.values().producer_heartbeat_time = 300;
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 1, kSave)),
            DownloadResponse(0x1010, 1));
  h_.store.saved[0] ^= 0xFF;  // the layout hash
  Reset();
  EXPECT_EQ(h_.dict.values().producer_heartbeat_time, 100);
}

TEST_F(StoreRestoreTest, SignaturesAndFailures) {
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 1, kLoad)),
            AbortResponse(0x1010, 1, 0x08000020));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1011, 2, kSave)),
            AbortResponse(0x1011, 2, 0x08000020));
  EXPECT_EQ(h_.store.saves, 0);
  h_.store.fail = true;
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1011, 1, kLoad)),
            AbortResponse(0x1011, 1, 0x08000000));
  h_.listener.veto_index = 0x1010;
  h_.listener.veto = SdoAbort::kDeviceState;
  h_.store.fail = false;
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1010, 1, kSave)),
            AbortResponse(0x1010, 1, 0x08000022));
  EXPECT_EQ(h_.store.saves, 1);
}

TEST(StoreRestoreWithoutPersistence, FailsCleanly) {
  od::Dictionary d;
  testing::FakeClock clock(testing::kNodeStartMicros);
  testing::FakeCanPort port(clock);
  Node node(port, clock, 1, d.od());
  node.Start();
  port.inbox.push_back(hal::CanFrame{
      0x601, 8, {0x23, 0x10, 0x10, 0x01, 0x73, 0x61, 0x76, 0x65}});
  node.Poll();
  ASSERT_EQ(port.sent.size(), 2u);
  EXPECT_EQ(testing::Hex(port.sent[1].frame),
            AbortResponse(0x1010, 1, 0x08000000));
}

TEST(StoreRestoreTypes, EveryTypeRoundTrips) {
  NodeHarness<test_od::Dictionary> h;
  h.Boot();
  h.dict.values().wide_values.big_signed = -1234567890123;
  h.dict.values().wide_values.precise = -0.125;
  h.dict.values().wide_values.key[1] = 0x55;
  std::memcpy(h.dict.values().name, "twelve bytes", 12);
  h.dict.values().gain = 2.5f;
  EXPECT_EQ(h.Sdo(DownloadRequest(0x1010, 1, kSave)),
            DownloadResponse(0x1010, 1));
  EXPECT_EQ(h.store.saved.size(), test_od::kImageSize);
  h.Nmt(0x81, 1);
  EXPECT_EQ(h.dict.values().wide_values.big_signed, -1234567890123);
  EXPECT_EQ(h.dict.values().wide_values.precise, -0.125);
  EXPECT_EQ(h.dict.values().wide_values.key[1], 0x55);
  EXPECT_EQ(std::string(h.dict.values().name, 12), "twelve bytes");
  EXPECT_EQ(h.dict.values().gain, 2.5f);
}

}  // namespace
}  // namespace cdra::canopen
