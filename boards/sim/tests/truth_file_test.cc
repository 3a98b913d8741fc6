// Truth files: the parser, its errors, and the round trip from the default
// arm file through boards/sim/arm_to_truth.py back to the generated
// PrototypeArm geometry.
#include "truth_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cdra/generated/prototype_arm.h"
#include "cdra/generated/roster.h"

namespace cdra::sim {
namespace {

const char kElbowOnly[] = R"(# a comment line
format cdra-sim-truth/1
module elbow   # the 2-2 module
joint revolute
cable -55 0 57   -51.5 0 80
cable 19 0 -82   28.5 0 80.5
)";

TEST(TruthFileTest, ReadsItsModuleSection) {
  core::ModuleGeometry<double> g;
  std::string error;
  ASSERT_TRUE(ParseTruth(kElbowOnly, "elbow", &g, &error)) << error;
  EXPECT_EQ(g.type, core::JointType::kRevolute);
  ASSERT_EQ(g.cables(), 2);
  EXPECT_EQ(g.base.col(0), core::Vec3<double>(-55, 0, 57));
  EXPECT_EQ(g.platform.col(1), core::Vec3<double>(28.5, 0, 80.5));
}

TEST(TruthFileTest, ErrorsNameTheLine) {
  core::ModuleGeometry<double> g;
  std::string error;
  EXPECT_FALSE(ParseTruth(kElbowOnly, "wrist", &g, &error));
  EXPECT_EQ(error, "truth file: no module wrist");
  EXPECT_FALSE(ParseTruth("format cdra-sim-truth/3\n", "elbow", &g, &error));
  EXPECT_EQ(error, "truth file line 1: expected 'format cdra-sim-truth/2'");
  EXPECT_FALSE(ParseTruth(std::string(kElbowOnly) + "cable 1 2 3 4 5\n",
                          "elbow", &g, &error));
  EXPECT_EQ(error,
            "truth file line 7: expected 'cable BX BY BZ PX PY PZ' (mm)");
  EXPECT_FALSE(ParseTruth(std::string(kElbowOnly) + "cable 1 2 3 4 5 6 7\n",
                          "elbow", &g, &error));
  EXPECT_EQ(error, "truth file line 7: unexpected '7'");
  EXPECT_FALSE(
      ParseTruth(std::string(kElbowOnly) + "spring 1\n", "elbow", &g, &error));
  EXPECT_EQ(error, "truth file line 7: unknown record 'spring'");
  EXPECT_FALSE(ParseTruth(std::string(kElbowOnly) + "module elbow\n", "elbow",
                          &g, &error));
  EXPECT_EQ(error, "truth file line 7: module elbow twice");
  EXPECT_FALSE(ParseTruth(std::string(kElbowOnly) + "cable 1 2 nan 4 5 6\n",
                          "elbow", &g, &error));
  EXPECT_FALSE(
      ParseTruth("format cdra-sim-truth/1\nmodule elbow\njoint revolute\n"
                 "cable 1 0 1 2 0 2\n",
                 "elbow", &g, &error));
  EXPECT_EQ(error, "truth file: module elbow needs 2 to 6 cables, has 1");
  EXPECT_FALSE(
      ParseTruth("format cdra-sim-truth/1\nmodule elbow\n"
                 "joint revolute\ncable 1 0 1 1 0 1\ncable 1 0 1 2 0 2\n",
                 "elbow", &g, &error));
  EXPECT_EQ(error, "truth file: module elbow cable 1 has zero length at home");
}

TEST(TruthFileTest, TheDefaultArmRoundTripsThroughArmToTruth) {
  const std::string out = ::testing::TempDir() + "cdra_sim_truth_test.txt";
  const std::string command = std::string(CDRA_PYTHON) + " " + CDRA_SOURCE_DIR +
                              "/boards/sim/arm_to_truth.py -o " + out;
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const core::ArmGeometry<double> arm = generated::PrototypeArm<double>();
  for (int k = 0; k < core::kModuleCount; ++k) {
    core::ModuleGeometry<double> g;
    std::string error;
    const char* const name = generated::kRoster[k].name;
    ASSERT_TRUE(ReadTruthFile(out, name, &g, &error)) << error;
    EXPECT_EQ(g.type, arm.module[k].type) << name;
    EXPECT_EQ(g.base, arm.module[k].base) << name;
    EXPECT_EQ(g.platform, arm.module[k].platform) << name;
    EXPECT_EQ(g.limits.lower.head(g.dof()),
              arm.module[k].limits.lower.head(g.dof()))
        << name;
    EXPECT_EQ(g.limits.upper.head(g.dof()),
              arm.module[k].limits.upper.head(g.dof()))
        << name;
  }
  core::ArmGeometry<double> masses;  // zero masses and gravity
  std::string error;
  ASSERT_TRUE(ReadTruthMasses(out, &masses, &error)) << error;
  EXPECT_EQ(masses.gravity, arm.gravity);
  for (int k = 0; k < core::kModuleCount; ++k) {
    EXPECT_EQ(masses.link[k].kg, arm.link[k].kg);
    EXPECT_EQ(masses.link[k].com, arm.link[k].com);
  }
  std::remove(out.c_str());
}

// Format 2's records: the joint limits, the link's mass, the gravity; what a
// file leaves out stays as the caller had it (the nominal arm's).
TEST(TruthFileTest, ReadsLimitsMassesAndGravity) {
  const std::string text = R"(format cdra-sim-truth/2
gravity 0 -9.8 0
module elbow
joint revolute
limits -0.1 2.0
mass 0.5 1 0 120
cable -55 0 57   -51.5 0 80
cable 19 0 -82   28.5 0 80
module wrist
joint spherical
cable 39 22.5 -50 34.6 -20 50
cable 39 22.5 -50 0 40 50
cable -39 22.5 -50 0 40 50
cable -39 22.5 -50 -34.6 -20 50
)";
  const core::ArmGeometry<double> nominal = generated::PrototypeArm<double>();
  core::ModuleGeometry<double> g = nominal.module[core::kElbow];
  std::string error;
  ASSERT_TRUE(ParseTruth(text, "elbow", &g, &error)) << error;
  EXPECT_EQ(g.limits.lower(0), -0.1);
  EXPECT_EQ(g.limits.upper(0), 2.0);
  core::ModuleGeometry<double> w = nominal.module[core::kWrist];
  ASSERT_TRUE(ParseTruth(text, "wrist", &w, &error)) << error;
  EXPECT_EQ(w.limits.upper, nominal.module[core::kWrist].limits.upper);
  core::ArmGeometry<double> arm = nominal;
  ASSERT_TRUE(ParseTruthMasses(text, &arm, &error)) << error;
  EXPECT_EQ(arm.gravity, Eigen::Vector3d(0, -9.8, 0));
  EXPECT_EQ(arm.link[core::kElbow].kg, 0.5);
  EXPECT_EQ(arm.link[core::kElbow].com, Eigen::Vector3d(1, 0, 120));
  EXPECT_EQ(arm.link[core::kWrist].kg, nominal.link[core::kWrist].kg);
  // A format 1 file (no such records) is still read.
  core::ModuleGeometry<double> old = nominal.module[core::kElbow];
  EXPECT_TRUE(ParseTruth(kElbowOnly, "elbow", &old, &error)) << error;
  EXPECT_FALSE(ParseTruth(std::string(kElbowOnly) + "limits 1 0\n", "elbow",
                          &old, &error));
  EXPECT_EQ(error, "truth file line 7: limits: LO above HI");
  EXPECT_FALSE(ParseTruth(std::string(kElbowOnly) + "mass -1 0 0 0\n", "elbow",
                          &old, &error));
  EXPECT_EQ(error,
            "truth file line 7: expected 'mass KG CX CY CZ' (kg >= 0, mm)");
  EXPECT_FALSE(ParseTruth(std::string(kElbowOnly) + "limits 0 1 0 1 0 1\n",
                          "elbow", &old, &error));
  EXPECT_EQ(error, "truth file: module elbow needs 2 numbers of limits, has 6");
}

}  // namespace
}  // namespace cdra::sim
