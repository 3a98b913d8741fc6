// The command line of the coupled arm and of the plant's imperfections
// (options.h: --arm, --payload, --control, --no-joint-stops, the drive's
// and the tension sensors' parameters).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "options.h"

namespace cdra::sim {
namespace {

bool Parse(std::vector<const char*> args, Options* o, std::string* error) {
  args.insert(args.begin(), "cdra-sim");
  return ParseOptions(static_cast<int>(args.size()), args.data(), "/run/x", o,
                      error);
}

TEST(ArmOptionsTest, TheArmNamesOneFilePerNode) {
  Options o;
  std::string error;
  ASSERT_TRUE(Parse(
      {"--arm", "--payload", "2.5", "--state-file", "/s/node-{node}.json"}, &o,
      &error))
      << error;
  EXPECT_TRUE(o.arm);
  EXPECT_EQ(o.payload_kg, 2.5);
  EXPECT_EQ(o.storage, "/run/x/node-{node}.nvm");
  EXPECT_EQ(ForNode(o.storage, 3), "/run/x/node-3.nvm");
  EXPECT_EQ(ForNode(o.state_file, 1), "/s/node-1.json");
  EXPECT_EQ(o.control, "/run/x/arm.ctl");
  EXPECT_EQ(o.channel, "239.74.163.2");
  EXPECT_TRUE(o.joint_stops);
}

TEST(ArmOptionsTest, ReadsThePlantsImperfections) {
  Options o;
  std::string error;
  ASSERT_TRUE(
      Parse({"--node-id", "2", "--no-joint-stops", "--torque-limit", "0.3",
             "--torque-constant", "0.05", "--current-limit=4", "--tension-gain",
             "26.5", "--tension-offset", "-0.02", "--control", "/c/n.ctl"},
            &o, &error))
      << error;
  EXPECT_FALSE(o.joint_stops);
  EXPECT_EQ(o.torque_limit_nm, 0.3);
  EXPECT_EQ(o.torque_constant_nm_per_a, 0.05);
  EXPECT_EQ(o.current_limit_a, 4.0);
  EXPECT_EQ(o.tension_gain_n_per_v, 26.5);
  EXPECT_EQ(o.tension_offset_v, -0.02);
  EXPECT_EQ(o.control, "/c/n.ctl");
  Options plain;
  ASSERT_TRUE(Parse({"--node-id", "2"}, &plain, &error));
  EXPECT_TRUE(plain.control.empty()) << "a module alone: no control socket";
}

TEST(ArmOptionsTest, BadValuesSayWhy) {
  const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
      {{"--arm", "--node-id", "1"},
       "--arm runs nodes 1, 2 and 3: no --node-id or --module"},
      {{"--arm", "--storage", "a.nvm"},
       "with --arm, --storage and --state-file name one file per node: put "
       "{node} in them (e.g. node-{node}.nvm)"},
      {{"--arm", "--start-pose", "0,0,0"},
       "--start-pose of the arm takes 7 angles "
       "(phi,theta,sigma,alpha,phi,theta,sigma), not 3"},
      {{"--node-id", "1", "--payload", "1"},
       "--payload needs --arm (a module alone has no tool tip)"},
      {{"--arm", "--payload", "-1"},
       "--payload must be a number >= 0 (kg), not '-1'"},
      {{"--node-id", "1", "--current-limit", "0"},
       "--current-limit must be a number > 0 (A), not '0'"},
      {{"--node-id", "1", "--tension-offset", "x"},
       "--tension-offset must be a number (V), not 'x'"},
  };
  for (const auto& [args, message] : cases) {
    Options o;
    std::string error;
    EXPECT_FALSE(Parse(args, &o, &error)) << message;
    EXPECT_EQ(error, message);
  }
}

}  // namespace
}  // namespace cdra::sim
