// The real firmware on the plant, closed loop, over an in-memory bus (the
// shared test doubles, fake_hal.h): the CANopen frames a host would send
// (NMT, SDO), and what the module does with them: boot-up and heartbeats,
// enabling (the cables pre-tensioned), a joint move the true platform
// follows, the e-stop, and parameters surviving a power cycle in storage.
#include "simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <utility>
#include <vector>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/lie.h"
#include "cdra/generated/prototype_arm.h"
#include "fake_hal.h"

namespace cdra::sim {
namespace {

using testing::FakeCanPort;
using testing::FakeEStop;
using testing::FakeStorage;

constexpr size_t kStorageBytes = 4096;

hal::CanFrame Frame(uint32_t id, std::vector<uint8_t> data) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(data.size());
  std::memcpy(f.data, data.data(), data.size());
  return f;
}

// One module controller, its plant and a host's view of its bus.
class Bench {
 public:
  Bench(int module, FakeStorage* storage)
      : Bench(module, generated::PrototypeArm<double>().module[module],
              storage) {}
  Bench(int module, const core::ModuleGeometry<double>& truth,
        FakeStorage* storage)
      : Bench(module, truth, Params(module), storage) {}
  Bench(int module, const core::ModuleGeometry<double>& truth,
        const PlantParams& params, FakeStorage* storage)
      : node_(static_cast<uint8_t>(module + 1)),
        sim_(truth, params, node_, port_, *storage, estop_) {}

  static PlantParams Params(int module) {
    PlantParams p;
    p.platform = DefaultPlatform(module);
    return p;
  }

  void Run(double seconds) {
    sim_.AdvanceTo(sim_.now_us() + static_cast<uint64_t>(seconds * 1e6));
  }

  // Frames sent since the last call.
  std::vector<hal::CanFrame> Take() {
    std::vector<hal::CanFrame> out;
    for (const testing::SentFrame& s : port_.sent) out.push_back(s.frame);
    port_.sent.clear();
    return out;
  }

  void Nmt(uint8_t command) {
    port_.inbox.push_back(Frame(0x000, {command, node_}));
    Run(0.002);
  }

  // Expedited SDO download; returns the server's answer (command byte).
  uint8_t Download(uint16_t index, uint8_t sub, uint32_t value, int size) {
    static const uint8_t kCommand[] = {0, 0x2F, 0x2B, 0x27, 0x23};
    port_.inbox.push_back(Frame(
        0x600u + node_,
        {kCommand[size], static_cast<uint8_t>(index),
         static_cast<uint8_t>(index >> 8), sub, static_cast<uint8_t>(value),
         static_cast<uint8_t>(value >> 8), static_cast<uint8_t>(value >> 16),
         static_cast<uint8_t>(value >> 24)}));
    return SdoAnswer(nullptr);
  }

  // Expedited SDO upload of up to 4 bytes.
  uint32_t Upload(uint16_t index, uint8_t sub) {
    port_.inbox.push_back(Frame(
        0x600u + node_, {0x40, static_cast<uint8_t>(index),
                         static_cast<uint8_t>(index >> 8), sub, 0, 0, 0, 0}));
    uint32_t value = 0;
    EXPECT_EQ(SdoAnswer(&value) & 0xE3, 0x43) << "index " << index;
    return value;
  }

  Simulation& sim() { return sim_; }
  FakeEStop& estop() { return estop_; }
  uint8_t node() const { return node_; }

 private:
  uint8_t SdoAnswer(uint32_t* value) {
    for (int k = 0; k < 100; ++k) {
      Run(0.001);
      for (const hal::CanFrame& f : Take()) {
        if (f.id != 0x580u + node_) continue;
        if (value) std::memcpy(value, f.data + 4, 4);
        return f.data[0];
      }
    }
    ADD_FAILURE() << "no SDO answer";
    return 0;
  }

  uint8_t node_;
  FakeCanPort port_;
  FakeEStop estop_;
  Simulation sim_;
};

constexpr uint16_t kControlword = 0x6040;
constexpr uint16_t kStatusword = 0x6041;
constexpr uint16_t kJointSetpoint = 0x2100;

void Enable(Bench* b) {
  EXPECT_EQ(b->Download(kControlword, 0, 0x06, 2), 0x60);
  EXPECT_EQ(b->Download(kControlword, 0, 0x07, 2), 0x60);
  EXPECT_EQ(b->Download(kControlword, 0, 0x0F, 2), 0x60);
}

TEST(SimulationTest, BootsWithBootUpThenHeartbeatsOnTheVirtualClock) {
  FakeStorage storage(kStorageBytes);
  Bench b(core::kShoulder, &storage);
  b.sim().Start();
  std::vector<hal::CanFrame> boot = b.Take();
  ASSERT_EQ(boot.size(), 1u);
  EXPECT_EQ(boot[0].id, 0x701u);
  EXPECT_EQ(boot[0].dlc, 1);
  EXPECT_EQ(boot[0].data[0], 0x00);
  b.Run(1.0);
  // 0x1017 = 100 ms, pre-operational (0x7F): ten in one virtual second.
  const std::vector<hal::CanFrame> beats = b.Take();
  ASSERT_EQ(beats.size(), 10u);
  for (const hal::CanFrame& f : beats) {
    EXPECT_EQ(f.id, 0x701u);
    EXPECT_EQ(f.data[0], 0x7F);
  }
  // Nothing is driven before the host enables the module.
  for (int i = 0; i < b.sim().plant().cables(); ++i) {
    EXPECT_EQ(b.sim().plant().torque(i), 0.0);
  }
}

// --stall-at: the firmware's main loop stops for the stall while the plant
// runs on, so its scheduler finds the control task that many periods late.
TEST(SimulationTest, AStallHoldsTheFirmwareWhileThePlantRunsOn) {
  FakeStorage storage(kStorageBytes);
  Bench b(core::kShoulder, &storage);
  b.sim().Start();
  b.Run(0.1);
  EXPECT_EQ(b.sim().app().scheduler().Stats(0).overruns, 0u);
  const uint64_t at = b.sim().now_us() + 5000;
  b.sim().StallAt(at, 20000);
  b.Run(0.1);
  EXPECT_EQ(b.sim().now_us(), at + 95000);
  const uint32_t missed = b.sim().app().scheduler().Stats(0).overruns;
  EXPECT_GE(missed, 19u);  // 20 periods without a step, within one
  EXPECT_LE(missed, 20u);
  b.sim().PollFirmware();
  EXPECT_EQ(b.sim().app().scheduler().Stats(0).overruns, missed);  // once
}

class ClosedLoopTest : public ::testing::TestWithParam<int> {};

// The joint targets of the move, well inside the modules' workspaces.
core::JointVector<double> Target(int module) {
  core::JointVector<double> q(module == core::kElbow ? 1 : 3);
  if (module == core::kElbow) {
    q << 0.6;
  } else if (module == core::kShoulder) {
    q << 0.5, 0.3, 0.1;
  } else {
    q << -0.4, 0.3, 0.1;
  }
  return q;
}

TEST_P(ClosedLoopTest, EnablingTensionsTheCablesAndAJointMoveIsFollowed) {
  const int module = GetParam();
  FakeStorage storage(kStorageBytes);
  Bench b(module, &storage);
  b.sim().Start();
  b.Run(0.2);
  b.Nmt(0x01);  // start
  Enable(&b);
  b.Run(0.5);
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x27u) << "operation enabled";
  const ModulePlant& plant = b.sim().plant();
  // The loops hold every cable within the tension limits (0x2060 sub 1
  // and 2: 5 N, 200 N), and the platform where it was.
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_GT(plant.tension(i), 5.0 * 0.9) << "cable " << i;
    EXPECT_LT(plant.tension(i), 200.0) << "cable " << i;
  }
  EXPECT_LT(core::LogSo3<double>(plant.rotation()).norm(), 0.01);

  const core::JointVector<double> q = Target(module);
  for (int k = 0; k < q.size(); ++k) {
    const int16_t raw = static_cast<int16_t>(std::lround(q(k) / 1e-4));
    EXPECT_EQ(b.Download(kJointSetpoint, static_cast<uint8_t>(k + 1),
                         static_cast<uint16_t>(raw), 2),
              0x60);
  }
  b.Run(3.0);
  const core::ModuleGeometry<double>& g = plant.geometry_mm();
  const Eigen::Matrix3d want = core::ModuleRotation(g, q);
  EXPECT_LT(
      core::LogSo3<double>(Eigen::Matrix3d(want.transpose() * plant.rotation()))
          .norm(),
      0.02);
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x27u) << "still enabled";
  EXPECT_EQ(b.Upload(0x603F, 0), 0u) << "no fault";
}

TEST_P(ClosedLoopTest, TheEStopFaultsTheModuleAndRemovesDrivePower) {
  FakeStorage storage(kStorageBytes);
  Bench b(GetParam(), &storage);
  b.sim().Start();
  b.Nmt(0x01);
  Enable(&b);
  b.Run(0.3);
  b.Take();
  b.estop().asserted = true;
  b.Run(0.1);
  bool emcy = false;
  for (const hal::CanFrame& f : b.Take()) {
    if (f.id == 0x080u + b.node() && f.data[0] == 0x06 && f.data[1] == 0xFF) {
      emcy = true;  // 0xFF06, errors.yaml "estop"
    }
  }
  EXPECT_TRUE(emcy);
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x4F, 0x08u) << "fault";
  for (int i = 0; i < b.sim().plant().cables(); ++i) {
    EXPECT_EQ(b.sim().plant().torque(i), 0.0);
  }
}

TEST_P(ClosedLoopTest, ReEnablingAfterAnUnpoweredSpellTakesUpTheSlack) {
  FakeStorage storage(kStorageBytes);
  Bench b(GetParam(), &storage);
  b.sim().Start();
  b.Nmt(0x01);
  Enable(&b);
  b.Run(0.5);
  // Disable operation: the drives lose power and the drums run free, the
  // cables' stretch unwinding them until every cable hangs slack.
  EXPECT_EQ(b.Download(kControlword, 0, 0x07, 2), 0x60);
  b.Run(20.0);
  const ModulePlant& plant = b.sim().plant();
  double slack = 0.0;
  for (int i = 0; i < plant.cables(); ++i) {
    slack = std::max(slack, plant.free_length_mm(i) - plant.length_mm(i));
  }
  EXPECT_GT(slack, 1.0) << "the spell left the cables slack";
  EXPECT_EQ(b.Download(kControlword, 0, 0x0F, 2), 0x60);
  b.Run(2.0);
  // Taken up (firmware/app take_up.h), then holding the pose it found:
  // target reached (bit 10), no fault, every cable taut.
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x46F, 0x427u) << "operation enabled";
  EXPECT_EQ(b.Upload(0x603F, 0), 0u) << "no fault";
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_GT(plant.tension(i), 5.0 * 0.9) << "cable " << i;
  }
}

std::string ModuleName(const ::testing::TestParamInfo<int>& info) {
  static const char* const kNames[] = {"Shoulder", "Elbow", "Wrist"};
  return kNames[info.param];
}

INSTANTIATE_TEST_SUITE_P(Modules, ClosedLoopTest,
                         ::testing::Values(core::kShoulder, core::kElbow,
                                           core::kWrist),
                         ModuleName);

// Moves an elbow whose plant has geometry `truth` to alpha = 0.6 rad; returns
// the angle the firmware reports (0x2202 sub 1, 1e-4 rad) and the true one.
std::pair<double, double> MoveElbow(const core::ModuleGeometry<double>& truth) {
  FakeStorage storage(kStorageBytes);
  Bench b(core::kElbow, truth, &storage);
  b.sim().Start();
  b.Nmt(0x01);
  Enable(&b);
  b.Run(0.3);
  EXPECT_EQ(b.Download(kJointSetpoint, 1, 6000, 2), 0x60);
  b.Run(3.0);
  const int16_t reported = static_cast<int16_t>(b.Upload(0x2202, 1));
  return {reported * 1e-4, b.sim().plant().joints()(0)};
}

TEST(SimulationTest, ThePlantFollowsItsTrueGeometryNotTheFirmwares) {
  const core::ModuleGeometry<double> nominal =
      generated::PrototypeArm<double>().module[core::kElbow];
  const auto [reported, actual] = MoveElbow(nominal);
  EXPECT_NEAR(reported, 0.6, 0.002);
  EXPECT_NEAR(actual, 0.6, 0.003);
  // The platform points 3 mm further out along x than the firmware thinks:
  // the firmware still believes it reached 0.6 rad, the true elbow does not
  // (the error a calibration, thesis chapter 6, would find).
  core::ModuleGeometry<double> truth = nominal;
  truth.platform.row(0).array() += 3.0;
  const auto [reported_off, actual_off] = MoveElbow(truth);
  EXPECT_NEAR(reported_off, 0.6, 0.005);
  EXPECT_GT(std::abs(actual_off - 0.6), 3 * std::abs(actual - 0.6) + 0.005)
      << "true " << actual << " with the nominal geometry, " << actual_off
      << " with the true one";
}

// Tension sensors whose true gain and offset are not the firmware's
// calibration (25 N/V, 0 V: 0x2040, 0x2041): the firmware reads
// T_fw = 25 (T / gain + offset), from zero tension with the drives off to the
// pre-tensioned cables once enabled.
TEST(SimulationTest, SensorGainAndOffsetErrorsReachTheFirmwaresReading) {
  constexpr double kGain = 27.5, kOffset = -0.04;  // 10 % gain, -1 N offset
  PlantParams params = Bench::Params(core::kElbow);
  TensionSensorParams sensor;
  sensor.gain_n_per_v = kGain;
  sensor.offset_v = kOffset;
  params.sensors.assign(2, sensor);
  FakeStorage storage(kStorageBytes);
  Bench b(core::kElbow, generated::PrototypeArm<double>().module[core::kElbow],
          params, &storage);
  b.sim().Start();
  b.Run(0.2);
  const auto reported = [&](int i) {
    return static_cast<int16_t>(b.Upload(0x2201, static_cast<uint8_t>(i + 1))) *
           0.01;
  };
  const auto fw = [&](double t) { return 25.0 * (t / kGain + kOffset); };
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(reported(i), fw(0.0), 0.011);
  b.Nmt(0x01);
  Enable(&b);
  b.Run(1.0);
  const ModulePlant& plant = b.sim().plant();
  for (int i = 0; i < 2; ++i) {
    const double t = plant.tension(i);
    EXPECT_GT(t, 5.0) << "cable " << i;
    EXPECT_NEAR(reported(i), fw(t), 0.02 * t) << "cable " << i;
    EXPECT_GT(std::fabs(reported(i) - t), 1.0) << "the error shows";
  }
}

TEST(SimulationTest, StoredParametersSurviveAPowerCycle) {
  FakeStorage storage(kStorageBytes);
  {
    Bench b(core::kElbow, &storage);
    b.sim().Start();
    EXPECT_EQ(b.Download(0x1017, 0, 250, 2), 0x60);         // heartbeat 250 ms
    EXPECT_EQ(b.Download(0x1010, 1, 0x65766173, 4), 0x60);  // "save"
  }
  Bench b(core::kElbow, &storage);
  b.sim().Start();
  EXPECT_EQ(b.Upload(0x1017, 0), 250u);
  b.Take();
  b.Run(1.0);
  EXPECT_EQ(b.Take().size(), 4u);  // heartbeats at 0.25, 0.5, 0.75, 1.0 s
}

}  // namespace
}  // namespace cdra::sim
