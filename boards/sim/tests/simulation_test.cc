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

// The e-stop quick-stops the module with its cables held (docs/safety.md):
// EMCY 0xFF06, Quick stop active, the drives powered, every cable taut and
// the platform where it was; no enable while the button is pressed.
TEST_P(ClosedLoopTest, TheEStopQuickStopsTheModuleHoldingItsCables) {
  FakeStorage storage(kStorageBytes);
  Bench b(GetParam(), &storage);
  b.sim().Start();
  b.Nmt(0x01);
  Enable(&b);
  b.Run(0.3);
  b.Take();
  const Eigen::Matrix3d before = b.sim().plant().rotation();
  b.estop().asserted = true;
  b.Run(0.5);
  bool emcy = false;
  for (const hal::CanFrame& f : b.Take()) {
    if (f.id == 0x080u + b.node() && f.data[0] == 0x06 && f.data[1] == 0xFF) {
      emcy = true;  // 0xFF06, errors.yaml "estop"
    }
  }
  EXPECT_TRUE(emcy);
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x07u) << "quick stop active";
  EXPECT_EQ(b.Upload(0x603F, 0), 0xFF06u);
  const ModulePlant& plant = b.sim().plant();
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_GT(plant.tension(i), 5.0 * 0.9) << "cable " << i;
    EXPECT_GT(plant.torque(i), 0.0) << "cable " << i;
  }
  EXPECT_LT(core::LogSo3<double>(
                Eigen::Matrix3d(before.transpose() * plant.rotation()))
                .norm(),
            0.005);
  // Pressed, an enable changes nothing; released, it resumes (16).
  EXPECT_EQ(b.Download(kControlword, 0, 0x0F, 2), 0x60);
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x07u);
  b.estop().asserted = false;
  b.Run(0.01);
  EXPECT_EQ(b.Download(kControlword, 0, 0x0F, 2), 0x60);
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x27u) << "operation enabled";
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

// --- Safety (docs/safety.md) ---------------------------------------------

double Turned(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to) {
  return core::LogSo3<double>(Eigen::Matrix3d(from.transpose() * to)).norm();
}

// The EMCY codes (and items) the node sent among `frames`.
std::vector<std::pair<uint16_t, uint8_t>> Emcys(
    const std::vector<hal::CanFrame>& frames, uint8_t node) {
  std::vector<std::pair<uint16_t, uint8_t>> out;
  for (const hal::CanFrame& f : frames) {
    if (f.id != 0x080u + node) continue;
    out.emplace_back(static_cast<uint16_t>(f.data[0] | f.data[1] << 8),
                     f.data[3]);
  }
  return out;
}

bool Sent(const std::vector<std::pair<uint16_t, uint8_t>>& emcys, uint16_t code,
          uint8_t item) {
  return std::find(emcys.begin(), emcys.end(), std::make_pair(code, item)) !=
         emcys.end();
}

// The module enabled and held for 1 s, cable 1 cut 1 ms from now (the
// frames so far taken).
void EnableThenCutCable1(Bench* b) {
  b->sim().Start();
  b->Nmt(0x01);
  Enable(b);
  b->Run(1.0);
  b->Take();
  b->sim().CutAt(b->sim().now_us() + 1000, 0);
}

// §2.3's redundancy: the shoulder (6 cables, n = 3) is still tension-closed
// at home without cable 1 (the rest need a 6.7 : 1 spread, within the
// bounds from the lower level), so it holds on the other five: EMCY 0xFF10
// for cable 1, 0x2208 = 1, still Operation enabled, the pose back where it
// was, every remaining cable taut and none over T_max + 10 %.
TEST(SafetyTest, TheShoulderHoldsOnFiveCablesWhenOneIsCut) {
  FakeStorage storage(kStorageBytes);
  Bench b(core::kShoulder, &storage);
  EnableThenCutCable1(&b);
  const ModulePlant& plant = b.sim().plant();
  const Eigen::Matrix3d before = plant.rotation();
  double worst = 0.0;
  double peak_n = 0.0;     // the first 0.1 s
  double settled_n = 0.0;  // after
  for (int k = 0; k < 1000; ++k) {
    b.Run(0.001);
    worst = std::max(worst, Turned(before, plant.rotation()));
    for (int i = 1; i < plant.cables(); ++i) {
      double& peak = k < 100 ? peak_n : settled_n;
      peak = std::max(peak, plant.tension(i));
    }
  }
  std::printf(
      "shoulder without cable 1: turned %.4f rad at most, tensions "
      "%.0f N at most in the first 0.1 s, %.0f N after\n",
      worst, peak_n, settled_n);
  const auto emcys = Emcys(b.Take(), b.node());
  EXPECT_TRUE(Sent(emcys, 0xFF10, 1));
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x27u) << "operation enabled";
  EXPECT_EQ(b.Upload(0x2208, 0), 1u);
  EXPECT_EQ(b.Upload(0x603F, 0), 0u);
  EXPECT_LT(worst, 0.05);  // measured 0.02 rad
  EXPECT_LT(Turned(before, plant.rotation()), 0.005);
  // A transient of some 10 ms above T_max (measured 262 N) while the
  // loops take the lost cable's share over; no fault (50 ms persistence).
  EXPECT_LT(peak_n, 300.0);
  EXPECT_LT(settled_n, 200.0);
  for (int i = 1; i < plant.cables(); ++i) {
    EXPECT_GT(plant.tension(i), 4.0) << "cable " << i + 1;
  }
  EXPECT_EQ(plant.torque(0), 0.0) << "the lost cable is unpowered";
  // It still moves, where the five are closed.
  const int16_t raw = static_cast<int16_t>(std::lround(0.2 / 1e-4));
  EXPECT_EQ(b.Download(kJointSetpoint, 2, static_cast<uint16_t>(raw), 2), 0x60);
  b.Run(2.0);
  EXPECT_NEAR(plant.joints()(1), 0.2, 0.01);
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x27u) << "operation enabled";
}

// The elbow's two cables are its minimum (n + 1): without one it has no
// tension closure, so it quick-stops holding the other (EMCY 0xFF11,
// 0x603F = 0xFF11, drives on), not a fault with the drives off.
TEST(SafetyTest, TheElbowQuickStopsWhenACableIsCut) {
  FakeStorage storage(kStorageBytes);
  Bench b(core::kElbow, &storage);
  EnableThenCutCable1(&b);
  b.Run(0.1);
  const auto emcys = Emcys(b.Take(), b.node());
  EXPECT_TRUE(Sent(emcys, 0xFF11, 1));
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x07u) << "quick stop active";
  EXPECT_EQ(b.Upload(0x603F, 0), 0xFF11u);
  EXPECT_EQ(b.Upload(0x2208, 0), 1u);
  EXPECT_EQ(b.sim().plant().torque(0), 0.0);
  EXPECT_GT(b.sim().plant().torque(1), 0.0) << "the other cable held";
}

// A moment on the platform from outside (--bump-at): the estimate of
// collision.h recovers it from the tensions (4.1), and the module reacts
// as 0x20A1 sub 2 says.
void Bump(Bench* b, double nm) {
  const Eigen::Vector3d m = b->node() == 2 ? Eigen::Vector3d(0.0, nm, 0.0)
                                           : Eigen::Vector3d(nm, 0.0, 0.0);
  b->sim().BumpAt(b->sim().now_us() + 1000, 300000, m);
}

TEST(SafetyTest, ACollisionQuickStopsTheModuleAndReportsTheMoment) {
  for (int module : {core::kShoulder, core::kElbow}) {
    FakeStorage storage(kStorageBytes);
    Bench b(module, &storage);
    b.sim().Start();
    b.Nmt(0x01);
    // The elbow's loops give way more (one cable each way): a bump that
    // trips 2 N m would first trip its following error; 1 N m here.
    const bool elbow = module == core::kElbow;
    if (elbow) {
      const float threshold = 1000.0f;
      uint32_t raw = 0;
      std::memcpy(&raw, &threshold, sizeof(raw));
      EXPECT_EQ(b.Download(0x20A1, 1, raw, 4), 0x60);
    }
    Enable(&b);
    b.Run(1.0);
    b.Take();
    const double nm = elbow ? 1.5 : 3.0;
    Bump(&b, nm);
    b.Run(0.2);
    const auto emcys = Emcys(b.Take(), b.node());
    EXPECT_TRUE(Sent(emcys, 0xFF12, 0)) << "module " << module;
    EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x07u) << "quick stop active";
    EXPECT_EQ(b.Upload(0x603F, 0), 0xFF12u);
    // 0x2209 sub 1: the moment applied, N mm (x; the elbow's one DOF, y).
    const uint32_t bits = b.Upload(0x2209, 1);
    float estimate = 0.0f;
    std::memcpy(&estimate, &bits, sizeof(estimate));
    EXPECT_NEAR(estimate, nm * 1e3, nm * 100.0) << "module " << module;
  }
}

TEST(SafetyTest, ACollisionWithYieldLetsThePlatformGiveWay) {
  FakeStorage storage(kStorageBytes);
  Bench b(core::kShoulder, &storage);
  b.sim().Start();
  b.Nmt(0x01);
  EXPECT_EQ(b.Download(0x20A1, 2, 1, 1), 0x60);  // yield
  Enable(&b);
  b.Run(1.0);
  b.Take();
  const ModulePlant& plant = b.sim().plant();
  const Eigen::Matrix3d before = plant.rotation();
  Bump(&b, 3.0);
  b.Run(0.3);
  const double pushed = Turned(before, plant.rotation());
  b.Run(1.0);
  const auto emcys = Emcys(b.Take(), b.node());
  EXPECT_TRUE(Sent(emcys, 0xFF12, 0));
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x07u) << "quick stop active";
  // Pushed away, it stays where it was left, the cables taut.
  EXPECT_GT(pushed, 0.05);
  EXPECT_NEAR(Turned(before, plant.rotation()), pushed, 0.5 * pushed);
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_GT(plant.tension(i), 4.0) << "cable " << i + 1;
  }
  std::printf("yield: pushed %.3f rad, then %.3f rad\n", pushed,
              Turned(before, plant.rotation()));
}

// The wrist at home without cable 1 is tension-closed, but only with a
// 27 : 1 spread, which the loops cannot hold (lost_cable.h): EMCY 0xFF11,
// and a quick stop in which the remaining cables hold the lower level on
// their tension loops. It swings to its stop (theta = 90 degrees) and
// rests there taut, the drives on: no fault.
TEST(SafetyTest, TheWristWithoutACableGoesLimpButTaut) {
  FakeStorage storage(kStorageBytes);
  Bench b(core::kWrist, &storage);
  EnableThenCutCable1(&b);
  const ModulePlant& plant = b.sim().plant();
  const Eigen::Matrix3d before = plant.rotation();
  b.Run(2.0);
  const auto emcys = Emcys(b.Take(), b.node());
  EXPECT_TRUE(Sent(emcys, 0xFF11, 1));
  for (const auto& e : emcys) {
    EXPECT_GE(e.first, 0xFF00u) << "a fault: EMCY " << std::hex << e.first;
  }
  EXPECT_EQ(b.Upload(kStatusword, 0) & 0x6F, 0x07u) << "quick stop active";
  EXPECT_EQ(b.Upload(0x603F, 0), 0xFF11u);
  EXPECT_EQ(b.Upload(0x2208, 0), 1u);
  const double level =
      b.sim().app().controller().parameters().distribution.lower_level_n;
  for (int i = 1; i < plant.cables(); ++i) {
    EXPECT_NEAR(plant.tension(i), level, 5.0) << "cable " << i + 1;
  }
  EXPECT_EQ(plant.torque(0), 0.0) << "the lost cable is unpowered";
  std::printf("wrist without cable 1: rests %.3f rad from home, theta %.3f\n",
              Turned(before, plant.rotation()), plant.joints()(1));
  EXPECT_GT(plant.joints()(1), 1.4) << "on its stop";
}

}  // namespace
}  // namespace cdra::sim
