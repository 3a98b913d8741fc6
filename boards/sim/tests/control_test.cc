// The runtime control channel: a client's datagram in, one JSON reply out,
// over a real UNIX datagram socket (control_channel.h), and the verbs
// (control_commands.h, control_verbs.h) acting on the coupled arm's plant.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "arm_plant.h"
#include "cdra/generated/prototype_arm.h"
#include "control_channel.h"
#include "control_commands.h"
#include "control_verbs.h"
#include "module_plant.h"

namespace cdra::sim {
namespace {

sockaddr_un Address(const std::string& path) {
  sockaddr_un a = {};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, path.c_str(), path.size());
  return a;
}

TEST(ControlTest, ThePayloadVerbSetsTheArmsPayload) {
  const core::ArmGeometry<double> arm = generated::PrototypeArm<double>();
  std::vector<ModulePlant> plants;
  plants.reserve(core::kModuleCount);
  for (int k = 0; k < core::kModuleCount; ++k) {
    plants.emplace_back(arm.module[k], PlantParams{});
  }
  ArmPlant plant(arm, {&plants[0], &plants[1], &plants[2]});
  ControlCommands commands;
  AddArmCommands(&commands, &plant);
  AddStatusCommand(
      &commands, [] { return uint64_t{1500000}; }, &plant);
  EXPECT_EQ(commands.Handle("payload 2.5"),
            "{\"ok\": true, \"payload_kg\": 2.5}");
  EXPECT_EQ(plant.payload_kg(), 2.5);
  EXPECT_EQ(commands.Handle("status"),
            "{\"ok\": true, \"time_s\": 1.500000, \"payload_kg\": 2.5}");
  EXPECT_EQ(commands.Handle("payload -1"),
            "{\"ok\": false, \"error\": \"payload takes one mass in kg, >= "
            "0\"}");
  EXPECT_EQ(commands.Handle("payload"),
            "{\"ok\": false, \"error\": \"payload takes one mass in kg, >= "
            "0\"}");
  EXPECT_EQ(plant.payload_kg(), 2.5) << "refused: unchanged";
  EXPECT_EQ(commands.Handle("cut \"x\""),
            "{\"ok\": false, \"error\": \"unknown command 'cut' (try help)\"}");
  EXPECT_EQ(commands.Handle("help"),
            "{\"ok\": true, \"commands\": [\"payload KG\", \"status\"]}");
}

TEST(ControlTest, ADatagramGetsItsReplyAtTheSendersAddress) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "cdra_control_test.ctl";
  ControlChannel channel;
  std::string error;
  ASSERT_TRUE(channel.Open(path, &error)) << error;
  // A stale socket file at the path is replaced.
  ControlChannel again;
  ASSERT_TRUE(again.Open(path, &error)) << error;

  const int client = socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(client, 0);
  const std::string client_path = dir + "cdra_control_test.client";
  unlink(client_path.c_str());
  const sockaddr_un me = Address(client_path);
  ASSERT_EQ(bind(client, reinterpret_cast<const sockaddr*>(&me), sizeof(me)),
            0);
  const sockaddr_un to = Address(path);
  const std::string command = "echo me";
  ASSERT_EQ(sendto(client, command.data(), command.size(), 0,
                   reinterpret_cast<const sockaddr*>(&to), sizeof(to)),
            static_cast<ssize_t>(command.size()));
  std::string seen;
  again.Poll([&](const std::string& c) {
    seen = c;
    return std::string("{\"ok\": true}");
  });
  EXPECT_EQ(seen, "echo me");
  char reply[64] = {};
  EXPECT_EQ(recv(client, reply, sizeof(reply) - 1, 0), 12);
  EXPECT_STREQ(reply, "{\"ok\": true}");
  close(client);
  unlink(client_path.c_str());

  ControlChannel bad;
  EXPECT_FALSE(bad.Open(std::string(200, 'x'), &error));
  EXPECT_EQ(error, "control socket path '" + std::string(200, 'x') +
                       "' must be 1 to 107 characters");
}

}  // namespace
}  // namespace cdra::sim
