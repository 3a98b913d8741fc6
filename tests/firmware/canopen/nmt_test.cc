// NMT slave (CiA 301 §7.3.2): boot-up, the states, the commands, and what
// each state allows.
#include <gtest/gtest.h>

#include <utility>

#include "cdra/canopen/generated/cdra_od.h"
#include "cdra/canopen/generated/test_od.h"
#include "node_harness.h"

namespace cdra::canopen {
namespace {

using testing::NodeHarness;
using testing::UploadRequest;

TEST(Nmt, BootUpThenPreOperational) {
  NodeHarness<od::Dictionary> h(2);
  EXPECT_EQ(h.node.state(), NmtState::kInitialising);
  h.node.Poll();  // not started: nothing
  EXPECT_TRUE(h.port.sent.empty());
  h.node.Start();
  ASSERT_EQ(h.port.sent.size(), 1u);
  EXPECT_EQ(h.port.sent[0].frame.id, 0x702u);
  EXPECT_EQ(testing::Hex(h.port.sent[0].frame), "00");
  EXPECT_EQ(h.node.state(), NmtState::kPreOperational);
  ASSERT_EQ(h.listener.resets.size(), 1u);
  EXPECT_EQ(h.listener.resets[0], ResetKind::kNode);
  ASSERT_EQ(h.listener.states.size(), 1u);
  EXPECT_EQ(h.listener.states[0],
            std::make_pair(NmtState::kInitialising, NmtState::kPreOperational));
}

TEST(Nmt, CommandsChangeStates) {
  NodeHarness<od::Dictionary> h;
  h.Boot();
  h.Nmt(0x01, 1);
  EXPECT_EQ(h.node.state(), NmtState::kOperational);
  h.Nmt(0x02, 1);
  EXPECT_EQ(h.node.state(), NmtState::kStopped);
  h.Nmt(0x80, 1);
  EXPECT_EQ(h.node.state(), NmtState::kPreOperational);
  h.Nmt(0x02, 0);  // broadcast
  EXPECT_EQ(h.node.state(), NmtState::kStopped);
  h.Nmt(0x01, 0);
  EXPECT_EQ(h.node.state(), NmtState::kOperational);
}

TEST(Nmt, IgnoresOtherNodesWrongLengthAndUnknownCommands) {
  NodeHarness<od::Dictionary> h;
  h.Boot();
  h.Nmt(0x01, 2);
  h.Receive(0x000, "01");      // DLC 1
  h.Receive(0x000, "010100");  // DLC 3
  h.Receive(0x000, "0301");    // no such command
  EXPECT_EQ(h.node.state(), NmtState::kPreOperational);
  EXPECT_TRUE(h.port.sent.empty());
}

TEST(Nmt, StoppedServesNoSdoPdoOrEmcyButHeartbeats) {
  NodeHarness<test_od::Dictionary> h;
  h.BootInto(NmtState::kStopped);
  EXPECT_EQ(h.Sdo(UploadRequest(0x1000, 0)), "");
  h.Receive(0x201, "01000200");  // RPDO1
  h.Receive(0x080, "");          // SYNC
  h.node.RaiseError(0x5000, kErrorGeneric);
  h.Advance(100);
  ASSERT_EQ(h.port.sent.size(), 1u);
  EXPECT_EQ(h.port.sent[0].frame.id, 0x701u);
  EXPECT_EQ(testing::Hex(h.port.sent[0].frame), "04");
  EXPECT_TRUE(h.listener.syncs.empty());
  EXPECT_TRUE(h.listener.rpdos.empty());
  // The error stays recorded though its EMCY was not sent.
  EXPECT_EQ(h.node.error_register(), kErrorGeneric);
}

TEST(Nmt, PreOperationalServesSdoAndSyncButNoPdo) {
  NodeHarness<test_od::Dictionary> h;
  h.Boot();
  EXPECT_EQ(h.Sdo(UploadRequest(0x1000, 0)), "4300100000000000");
  h.Receive(0x080, "");
  EXPECT_EQ(h.listener.syncs.size(), 1u);
  EXPECT_TRUE(h.SentWithId(0x181).empty());
  h.Receive(0x301, "05000000C03F");  // RPDO2 (event-driven)
  EXPECT_EQ(h.dict.values().mode, 0);
}

TEST(Nmt, StoppingEndsAnSdoTransfer) {
  NodeHarness<test_od::Dictionary> h;
  h.Boot();
  EXPECT_EQ(h.Sdo(UploadRequest(0x2030, 2)), "4130200208000000");
  h.Nmt(0x02, 1);
  h.Nmt(0x80, 1);
  EXPECT_EQ(h.Sdo("6000000000000000"),
            testing::AbortResponse(0, 0, 0x05040001));
}

TEST(Nmt, ResetCommunicationReloadsOnlyCommunicationParameters) {
  NodeHarness<od::Dictionary> h;
  h.BootInto(NmtState::kOperational);
  h.dict.values().producer_heartbeat_time = 50;
  h.dict.values().loop_gains.position_kp = 9.0f;
  h.dict.values().cable_length[0] = 123;
  h.Nmt(0x82, 1);
  EXPECT_EQ(h.dict.values().producer_heartbeat_time, 100);
  EXPECT_EQ(h.dict.values().loop_gains.position_kp, 9.0f);
  EXPECT_EQ(h.dict.values().cable_length[0], 123);
  EXPECT_EQ(h.node.state(), NmtState::kPreOperational);
  EXPECT_EQ(h.SentWithId(0x701), std::vector<std::string>{"00"});
  EXPECT_EQ(h.listener.resets.back(), ResetKind::kCommunication);
}

TEST(Nmt, ResetNodeReloadsEverything) {
  NodeHarness<od::Dictionary> h;
  h.BootInto(NmtState::kOperational);
  h.dict.values().producer_heartbeat_time = 50;
  h.dict.values().loop_gains.position_kp = 9.0f;
  h.dict.values().cable_length[0] = 123;
  h.Nmt(0x81, 0);
  EXPECT_EQ(h.dict.values().producer_heartbeat_time, 100);
  EXPECT_EQ(h.dict.values().loop_gains.position_kp,
            od::kDefaults.loop_gains.position_kp);
  EXPECT_EQ(h.dict.values().cable_length[0], 0);
  EXPECT_EQ(h.SentWithId(0x701), std::vector<std::string>{"00"});
  EXPECT_EQ(h.listener.resets.back(), ResetKind::kNode);
  // Through initialising back to pre-operational.
  const size_t n = h.listener.states.size();
  ASSERT_GE(n, 2u);
  EXPECT_EQ(h.listener.states[n - 2],
            std::make_pair(NmtState::kOperational, NmtState::kInitialising));
  EXPECT_EQ(h.listener.states[n - 1],
            std::make_pair(NmtState::kInitialising, NmtState::kPreOperational));
}

}  // namespace
}  // namespace cdra::canopen
