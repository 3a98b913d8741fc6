// RPDOs and TPDOs with the EDS's static mappings (CiA 301 §7.2.2): SYNC and
// event transmission, event timer, inhibit time, deadlines, length errors,
// and the rules for writing PDO communication parameters.
#include <gtest/gtest.h>

#include <string>
#include <vector>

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

class PdoTest : public ::testing::Test {
 protected:
  void SetUp() override { h_.BootInto(NmtState::kOperational); }
  NodeHarness<test_od::Dictionary> h_;
};

TEST_F(PdoTest, SynchronousRpdoIsWrittenAtTheNextSync) {
  h_.Receive(0x201, "34127856");
  EXPECT_EQ(h_.dict.values().setpoint[0], 0);
  EXPECT_TRUE(h_.listener.rpdos.empty());
  h_.Receive(0x080, "");
  EXPECT_EQ(h_.dict.values().setpoint[0], 0x1234);
  EXPECT_EQ(h_.dict.values().setpoint[1], 0x5678);
  EXPECT_EQ(h_.listener.rpdos, std::vector<size_t>{0});
}

TEST_F(PdoTest, EventRpdoIsWrittenAtOnceSkippingTheDummy) {
  h_.Receive(0x301, "05AA0000C03F");  // mode 5, dummy byte, gain 1.5
  EXPECT_EQ(h_.dict.values().mode, 5);
  EXPECT_EQ(h_.dict.values().gain, 1.5f);
  EXPECT_EQ(h_.listener.rpdos, std::vector<size_t>{1});
}

TEST_F(PdoTest, WrongLengthRpdoIsNotProcessed) {
  h_.Receive(0x301, "05AA0000");  // 4 of 6 bytes
  EXPECT_EQ(h_.dict.values().mode, 0);
  EXPECT_EQ(h_.SentWithId(0x081), std::vector<std::string>{"1082110204000000"});
  h_.Receive(0x301, "05AA0000C03F00");  // 7 of 6 bytes
  h_.node.Poll();
  EXPECT_EQ(h_.dict.values().mode, 0);
  EXPECT_EQ(h_.SentWithId(0x081).back(), "2082110207000000");
  EXPECT_TRUE(h_.listener.rpdos.empty());
  // A good one clears both.
  h_.Receive(0x301, "05AA0000C03F");
  h_.node.Poll();
  EXPECT_EQ(h_.SentWithId(0x081).back(), "0000000000000000");
  EXPECT_EQ(h_.node.error_register(), 0);
}

TEST_F(PdoTest, RpdoDeadlineRaisesEmcy) {
  h_.Advance(500);  // no deadline before the first RPDO
  EXPECT_TRUE(h_.SentWithId(0x081).empty());
  h_.Receive(0x301, "05AA0000C03F");
  h_.Advance(99);
  EXPECT_TRUE(h_.SentWithId(0x081).empty());
  h_.Advance(1);
  EXPECT_EQ(h_.SentWithId(0x081), std::vector<std::string>{"5082110200000000"});
  h_.Advance(500);
  EXPECT_EQ(h_.SentWithId(0x081).size(), 1u);
  h_.Receive(0x301, "05AA0000C03F");
  h_.node.Poll();
  EXPECT_EQ(h_.SentWithId(0x081).back(), "0000000000000000");
}

TEST_F(PdoTest, SyncTpdoEveryNthSync) {
  h_.dict.values().measurement[0] = 0x0102;
  h_.dict.values().measurement[1] = 0x0304;
  for (int i = 0; i < 4; ++i) h_.Receive(0x080, "");
  EXPECT_EQ(h_.SentWithId(0x181),
            (std::vector<std::string>{"02010403", "02010403"}));
}

TEST_F(PdoTest, AcyclicSyncTpdoWaitsForAnEvent) {
  h_.Receive(0x080, "");
  EXPECT_TRUE(h_.SentWithId(0x381).empty());
  h_.dict.values().measurement[0] = 7;
  h_.node.TriggerTpdo(2);
  h_.node.Poll();
  EXPECT_TRUE(h_.SentWithId(0x381).empty());
  h_.Receive(0x080, "");
  h_.Receive(0x080, "");
  EXPECT_EQ(h_.SentWithId(0x381), std::vector<std::string>{"0700"});
}

TEST_F(PdoTest, EventTpdoOnEntryEventTimerAndInhibit) {
  // TPDO2: event timer 50 ms, inhibit 10 ms; sent once on entering
  // operational.
  h_.Nmt(0x80, 1);
  h_.port.sent.clear();
  h_.Nmt(0x01, 1);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 1u);
  h_.Advance(49);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 1u);
  h_.Advance(1);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 2u);
  // An application event at once, another inside the inhibit time.
  h_.dict.values().measurement[2] = 0x0A0B;
  h_.node.TriggerTpdo(1);
  h_.Advance(9);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 2u);
  h_.Advance(1);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 3u);
  EXPECT_EQ(h_.SentWithId(0x281).back(), "0B0A00");
  h_.node.TriggerTpdo(1);
  h_.Advance(9);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 3u);
  h_.Advance(1);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 4u);
  // The event timer restarted with the last frame.
  h_.Advance(49);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 4u);
  h_.Advance(1);
  EXPECT_EQ(h_.SentWithId(0x281).size(), 5u);
}

TEST_F(PdoTest, MappedErrorRegisterFollowsErrors) {
  h_.node.RaiseError(0x8110, kErrorCommunication);
  h_.node.TriggerTpdo(1);
  h_.Advance(10);
  EXPECT_EQ(h_.SentWithId(0x281).back(), "000011");
}

TEST_F(PdoTest, NoPdosOutsideOperational) {
  h_.Nmt(0x80, 1);
  h_.Receive(0x301, "05AA0000C03F");
  h_.Receive(0x080, "");
  h_.Advance(200);
  EXPECT_EQ(h_.dict.values().mode, 0);
  EXPECT_TRUE(h_.SentWithId(0x181).empty());
  EXPECT_TRUE(h_.SentWithId(0x281).empty());
}

TEST_F(PdoTest, LeavingOperationalDropsBufferedRpdoData) {
  h_.Receive(0x201, "34127856");
  h_.Nmt(0x80, 1);
  h_.Nmt(0x01, 1);
  h_.Receive(0x080, "");
  EXPECT_EQ(h_.dict.values().setpoint[0], 0);
}

TEST_F(PdoTest, CobIdChangesOnlyThroughInvalid) {
  // Valid, another CAN-ID: refused.
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1400, 1, "21040000")),
            AbortResponse(0x1400, 1, 0x06090030));
  // Invalidate, change, validate.
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1400, 1, "01020080")),
            DownloadResponse(0x1400, 1));
  h_.Receive(0x201, "34127856");
  h_.Receive(0x080, "");
  EXPECT_EQ(h_.dict.values().setpoint[0], 0);  // disabled
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1400, 1, "21040000")),
            DownloadResponse(0x1400, 1));
  h_.Receive(0x421, "34127856");
  h_.Receive(0x080, "");
  EXPECT_EQ(h_.dict.values().setpoint[0], 0x1234);
  // Restricted CAN-IDs and 29-bit ids are refused.
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1401, 1, "01030080")),
            DownloadResponse(0x1401, 1));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1401, 1, "81050000")),
            AbortResponse(0x1401, 1, 0x06090030));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1401, 1, "01030020")),
            AbortResponse(0x1401, 1, 0x06090030));
}

TEST_F(PdoTest, TransmissionTypeAndInhibitRules) {
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1800, 2, "FC")),  // RTR only
            AbortResponse(0x1800, 2, 0x06090030));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1400, 2, "F1")),  // reserved
            AbortResponse(0x1400, 2, 0x06090030));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1801, 3, "1400")),  // while valid
            AbortResponse(0x1801, 3, 0x06090030));
  // TPDO1 from every 2nd SYNC to every SYNC, while operational.
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1800, 2, "01")),
            DownloadResponse(0x1800, 2));
  h_.Receive(0x080, "");
  EXPECT_EQ(h_.SentWithId(0x181).size(), 1u);
  // TPDO1 to event-driven with a 20 ms event timer.
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1800, 5, "1400")),
            DownloadResponse(0x1800, 5));
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1800, 2, "FF")),
            DownloadResponse(0x1800, 2));
  h_.Advance(100);
  EXPECT_GE(h_.SentWithId(0x181).size(), 6u);
}

TEST_F(PdoTest, MappingIsStatic) {
  EXPECT_EQ(h_.Sdo(DownloadRequest(0x1A00, 1, "10012020")),
            AbortResponse(0x1A00, 1, 0x06010002));
  EXPECT_EQ(h_.Sdo(UploadRequest(0x1A00, 0)), "4F001A0002000000");
}

TEST(PdoRealDictionary, TpdoCobIdsCarryTheNodeIdAndNoRtr) {
  NodeHarness<od::Dictionary> h(2);
  h.BootInto(NmtState::kOperational);
  EXPECT_EQ(h.Sdo(UploadRequest(0x1801, 1)), "4301180182020040");
  h.dict.values().cable_length[0] = 16725;
  h.Receive(0x080, "");
  h.Receive(0x080, "");
  EXPECT_EQ(h.SentWithId(0x182).size(), 2u);
  EXPECT_EQ(h.SentWithId(0x282), std::vector<std::string>{"5541000000000000"});
  EXPECT_EQ(h.SentWithId(0x382).size(), 1u);
  EXPECT_EQ(h.SentWithId(0x482).size(), 1u);
}

// cdra's RPDO4 (0x1403, no RPDO2 or RPDO3): served on 0x500 + n, its six
// bytes the joint velocity setpoints 0x2120; at a SYNC the RPDOs are applied
// highest number first, so RPDO1 finds RPDO4's data written.
TEST(PdoRealDictionary, Rpdo4IsServedAndAppliedBeforeRpdo1) {
  NodeHarness<od::Dictionary> h(3);
  h.BootInto(NmtState::kOperational);
  EXPECT_EQ(h.Sdo(UploadRequest(0x1403, 1)), "4303140103050000");
  h.Receive(0x503, "E80318FC0000");  // 0.1, -0.1, 0 rad/s
  h.Receive(0x203, "0F00102700000000");
  EXPECT_TRUE(h.listener.rpdos.empty());  // synchronous: at the next SYNC
  h.Receive(0x080, "");
  EXPECT_EQ(h.listener.rpdos, (std::vector<size_t>{3, 0}));
  EXPECT_EQ(h.dict.values().joint_velocity_setpoint[0], 1000);
  EXPECT_EQ(h.dict.values().joint_velocity_setpoint[1], -1000);
  EXPECT_EQ(h.dict.values().joint_angle_setpoint[0], 10000);
  // RPDO2 and RPDO3 are absent: their COB-IDs are nobody's.
  h.Receive(0x303, "000000000000");
  h.Receive(0x080, "");
  EXPECT_EQ(h.listener.rpdos.size(), 2u);
}

}  // namespace
}  // namespace cdra::canopen
