#include "options.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cdra::sim {
namespace {

bool Parse(std::vector<const char*> args, Options* o, std::string* error) {
  args.insert(args.begin(), "cdra-sim");
  return ParseOptions(static_cast<int>(args.size()), args.data(), "/run/x", o,
                      error);
}

TEST(OptionsTest, DefaultsFollowTheNodeId) {
  Options o;
  std::string error;
  ASSERT_TRUE(Parse({"--node-id", "2"}, &o, &error)) << error;
  EXPECT_EQ(o.node_id, 2);
  EXPECT_EQ(o.module, "elbow");  // arm/roster.yaml
  EXPECT_EQ(o.module_index, 1);
  EXPECT_EQ(o.interface, BusInterface::kUdpMulticast);
  EXPECT_EQ(o.channel, "239.74.163.2");
  EXPECT_EQ(o.port, 43113);
  EXPECT_EQ(o.clock_scale, 1.0);
  EXPECT_EQ(o.storage, "/run/x/node-2.nvm");
  EXPECT_TRUE(o.truth.empty());
  EXPECT_LT(o.stall_at_s, 0.0);  // no stall
}

TEST(OptionsTest, ReadsEveryOption) {
  Options o;
  std::string error;
  ASSERT_TRUE(Parse({"--node-id=7", "--module",        "wrist", "--interface",
                     "socketcan",   "--channel",       "vcan1", "--truth",
                     "t.txt",       "--clock-scale",   "0.1",   "--storage",
                     "s.nvm",       "--tension-noise", "0.2",   "--seed",
                     "9",           "--duration",      "2.5",   "--state-file",
                     "st.json",     "--stall-at",      "1.5",   "--stall-ms",
                     "20",          "--quiet"},
                    &o, &error))
      << error;
  EXPECT_EQ(o.node_id, 7);
  EXPECT_EQ(o.module, "wrist");
  EXPECT_EQ(o.interface, BusInterface::kSocketCan);
  EXPECT_EQ(o.channel, "vcan1");
  EXPECT_EQ(o.truth, "t.txt");
  EXPECT_EQ(o.clock_scale, 0.1);
  EXPECT_EQ(o.storage, "s.nvm");
  EXPECT_EQ(o.tension_noise_n, 0.2);
  EXPECT_EQ(o.seed, 9u);
  EXPECT_EQ(o.duration_s, 2.5);
  EXPECT_EQ(o.state_file, "st.json");
  EXPECT_EQ(o.stall_at_s, 1.5);
  EXPECT_EQ(o.stall_ms, 20.0);
  EXPECT_TRUE(o.quiet);
  ASSERT_TRUE(
      Parse({"--node-id", "1", "--interface", "socketcan"}, &o, &error));
  EXPECT_EQ(o.channel, "vcan0");
}

TEST(OptionsTest, TheSafetyTestsOptions) {
  Options o;
  std::string error;
  EXPECT_EQ(o.cut_cable, 0);    // no cut
  EXPECT_LT(o.bump_at_s, 0.0);  // no bump
  ASSERT_TRUE(
      Parse({"--node-id", "3", "--cut-cable", "2", "--cut-at", "1.5",
             "--bump-at=2", "--bump-nm", "1,0,-0.5", "--bump-ms", "100"},
            &o, &error))
      << error;
  EXPECT_EQ(o.cut_cable, 2);
  EXPECT_EQ(o.cut_at_s, 1.5);
  EXPECT_EQ(o.bump_at_s, 2.0);
  EXPECT_EQ(o.bump_nm, (std::vector<double>{1.0, 0.0, -0.5}));
  EXPECT_EQ(o.bump_ms, 100.0);
}

TEST(OptionsTest, StartPoseAndHomingClamps) {
  Options o;
  std::string error;
  EXPECT_TRUE(o.start_pose.empty());
  EXPECT_FALSE(o.homing_clamps);
  ASSERT_TRUE(Parse(
      {"--node-id", "1", "--start-pose", "0.5,-0.2,0.05", "--homing-clamps"},
      &o, &error))
      << error;
  EXPECT_EQ(o.start_pose, (std::vector<double>{0.5, -0.2, 0.05}));
  EXPECT_TRUE(o.homing_clamps);
  Options elbow;
  ASSERT_TRUE(Parse({"--node-id", "2", "--start-pose=0.3"}, &elbow, &error))
      << error;
  EXPECT_EQ(elbow.start_pose, (std::vector<double>{0.3}));
}

TEST(OptionsTest, ClockChoices) {
  std::string error;
  Options fast;
  ASSERT_TRUE(Parse({"--node-id", "1", "--fast"}, &fast, &error));
  EXPECT_EQ(fast.clock_scale, 0.0);
  Options clock;
  ASSERT_TRUE(Parse({"--node-id", "1", "--clock", "fast"}, &clock, &error));
  EXPECT_EQ(clock.clock_scale, 0.0);
  Options last;  // the last one wins
  ASSERT_TRUE(Parse({"--node-id", "1", "--fast", "--realtime"}, &last, &error));
  EXPECT_EQ(last.clock_scale, 1.0);
}

TEST(OptionsTest, HelpNeedsNothingElse) {
  Options o;
  std::string error;
  ASSERT_TRUE(Parse({"--help"}, &o, &error));
  EXPECT_TRUE(o.help);
}

TEST(OptionsTest, BadCommandLinesSayWhy) {
  const std::vector<std::vector<const char*>> bad = {
      {},
      {"--node-id", "0"},
      {"--node-id", "128"},
      {"--node-id", "1x"},
      {"--node-id", "4"},  // no default module
      {"--node-id", "1", "--module", "hand"},
      {"--node-id", "1", "--interface", "pcan"},
      {"--node-id", "1", "--clock-scale", "0"},
      {"--node-id", "1", "--clock-scale", "-1"},
      {"--node-id", "1", "--clock", "slow"},
      {"--node-id", "1", "--duration", "0"},
      {"--node-id", "1", "--tension-noise", "-0.1"},
      {"--node-id", "1", "--port", "70000"},
      {"--node-id", "1", "--stall-at", "-1"},
      {"--node-id", "1", "--stall-ms", "0"},
      {"--node-id", "1", "--fast=1"},
      {"--node-id", "1", "--channel"},
      {"--node-id", "1", "--bogus"},
      {"--node-id", "1", "--start-pose", "0.1"},      // three angles
      {"--node-id", "2", "--start-pose", "0,0,0.1"},  // one angle
      {"--node-id", "1", "--start-pose", "0,,0.1"},   // empty
      {"--node-id", "1", "--start-pose", "0,0,4"},    // beyond pi
      {"--node-id", "1", "--homing-clamps=1"},        // takes no value
      {"--node-id", "1", "--cut-cable", "0"},
      {"--node-id", "1", "--cut-cable", "9"},
      {"--node-id", "1", "--cut-at", "-1"},
      {"--node-id", "1", "--bump-at", "1"},  // no moment
      {"--node-id", "1", "--bump-at", "1", "--bump-nm", "1,2"},
      {"--node-id", "1", "--bump-at", "1", "--bump-nm", "1,x,2"},
      {"--node-id", "1", "--bump-ms", "0"},
  };
  for (const auto& args : bad) {
    Options o;
    std::string error;
    EXPECT_FALSE(Parse(args, &o, &error));
    EXPECT_FALSE(error.empty());
  }
}

}  // namespace
}  // namespace cdra::sim
