// cdra-sim: one module controller of the cdra arm, simulated. The real
// firmware application runs against a plant model on a virtual CAN bus
// (SocketCAN or python-can's udp_multicast) and a virtual clock. Usage:
// options.h, boards/sim/README.md.
#include <poll.h>
#include <signal.h>
#include <time.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "arm_simulation.h"
#include "bus_port.h"
#include "cdra/generated/prototype_arm.h"
#include "cdra/generated/roster.h"
#include "control_channel.h"
#include "control_commands.h"
#include "control_verbs.h"
#include "estop.h"
#include "file_storage.h"
#include "module_plant.h"
#include "options.h"
#include "pacer.h"
#include "simulation.h"
#include "socketcan_port.h"
#include "state_file.h"
#include "truth_file.h"
#include "udp_multicast_port.h"

namespace cdra::sim {
namespace {

// The main loop's pass: one firmware control period of virtual time.
constexpr uint64_t kQuantumUs = 1000;
constexpr uint64_t kStatePeriodUs = 100000;

volatile std::sig_atomic_t g_stop = 0;

void OnStop(int /*signal*/) { g_stop = 1; }

void InstallStopHandlers() {
  struct sigaction sa = {};
  sa.sa_handler = OnStop;  // no SA_RESTART: ppoll returns at once
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

uint64_t WallMicros() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000u +
         static_cast<uint64_t>(ts.tv_nsec) / 1000u;
}

std::unique_ptr<BusPort> OpenBus(const Options& o, std::string* error) {
  if (o.interface == BusInterface::kSocketCan) {
    auto port = std::make_unique<SocketCanPort>();
    if (!port->Open(o.channel, error)) return nullptr;
    return port;
  }
  auto port = std::make_unique<UdpMulticastPort>();
  UdpMulticastOptions u;
  u.group = o.channel;
  u.port = o.port;
  if (!port->Open(u, error)) return nullptr;
  return port;
}

bool LoadGeometry(const Options& o, int module_index,
                  core::ModuleGeometry<double>* g, std::string* error) {
  *g = generated::PrototypeArm<double>().module[module_index];
  if (o.truth.empty()) return true;
  return ReadTruthFile(o.truth, generated::kRoster[module_index].name, g,
                       error);
}

// `start`: the module's angles at power-on (empty: home).
PlantParams MakePlantParams(const Options& o, int module_index, int cables,
                            std::vector<double> start) {
  PlantParams p;
  p.platform = DefaultPlatform(module_index);
  p.seed = o.seed + static_cast<uint32_t>(o.arm ? module_index : 0);
  TensionSensorParams sensor;
  sensor.noise_n = o.tension_noise_n;
  sensor.gain_n_per_v = o.tension_gain_n_per_v;
  sensor.offset_v = o.tension_offset_v;
  p.sensors.assign(cables, sensor);
  p.drive.torque_constant_nm_per_a = o.torque_constant_nm_per_a;
  p.drive.current_limit_a = o.current_limit_a;
  p.drive.torque_limit_nm = o.torque_limit_nm;
  p.joint_stops.enabled = o.joint_stops;
  p.start_joints = std::move(start);
  p.homing_clamps = o.homing_clamps;
  return p;
}

// Sleeps until wall time `deadline_us` or until one of `fds` has input.
void Wait(const std::vector<int>& fds, uint64_t deadline_us) {
  const uint64_t now = WallMicros();
  if (deadline_us <= now) return;
  const uint64_t us = deadline_us - now;
  timespec timeout = {static_cast<time_t>(us / 1000000u),
                      static_cast<long>(us % 1000000u) * 1000};
  std::vector<pollfd> poll_fds;
  for (const int fd : fds) {
    if (fd >= 0) poll_fds.push_back({fd, POLLIN, 0});
  }
  ppoll(poll_fds.data(), poll_fds.size(), &timeout, nullptr);
}

std::string BusName(const Options& o) {
  if (o.interface == BusInterface::kSocketCan) return "socketcan " + o.channel;
  return "udp_multicast " + o.channel + ":" + std::to_string(o.port);
}

std::string ClockName(const Options& o) {
  char clock[32] = "fast";
  if (o.clock_scale > 0.0)
    std::snprintf(clock, sizeof(clock), "x%g", o.clock_scale);
  return clock;
}

std::string Describe(const Options& o, const ModulePlant& plant) {
  char text[512];
  std::snprintf(text, sizeof(text),
                "cdra-sim: node %d, %s module (%d cables, %s geometry), on %s, "
                "virtual clock %s, storage %s",
                o.node_id, o.module.c_str(), plant.cables(),
                o.truth.empty() ? "nominal" : "truth-file", BusName(o).c_str(),
                ClockName(o).c_str(), o.storage.c_str());
  return text;
}

void PrintStop(int node_id, const Simulation& sim, const BusPort& port,
               const Pacer& pacer) {
  const BusStats& s = port.stats();
  std::fprintf(stderr,
               "cdra-sim: node %d stopped at %.3f s of virtual time; frames "
               "sent %llu (%llu failed), received %llu, ignored %llu, "
               "malformed %llu, overflowed %llu; fell behind the clock %u "
               "times; scheduler overruns %u\n",
               node_id, static_cast<double>(sim.now_us()) * 1e-6,
               static_cast<unsigned long long>(s.sent),
               static_cast<unsigned long long>(s.send_failed),
               static_cast<unsigned long long>(s.received),
               static_cast<unsigned long long>(s.ignored),
               static_cast<unsigned long long>(s.malformed),
               static_cast<unsigned long long>(s.overflowed), pacer.slips(),
               sim.app().scheduler().TotalOverruns());
}

// The paced (or --fast) main loop shared by a module and the arm: `pump`
// takes in frames and commands, `advance` runs to a virtual time, `now` is
// the virtual time, `report` writes the state files.
template <typename Pump, typename Advance, typename Now, typename Report>
void MainLoop(const Options& o, const std::vector<int>& fds, Pacer* pacer,
              Pump pump, Advance advance, Now now, Report report) {
  pacer->Anchor(WallMicros(), now());
  const uint64_t end_us = o.duration_s > 0.0
                              ? static_cast<uint64_t>(o.duration_s * 1e6)
                              : UINT64_MAX;
  uint64_t next_state_us = 0;
  while (!g_stop && now() < end_us) {
    pump();
    uint64_t target =
        pacer->paced() ? pacer->Due(WallMicros(), now()) : now() + kQuantumUs;
    if (target > end_us) target = end_us;
    advance(target);
    if (!o.state_file.empty() && now() >= next_state_us) {
      report();
      next_state_us = now() + kStatePeriodUs;
    }
    if (pacer->paced()) {
      Wait(fds, pacer->WallAt((now() / kQuantumUs + 1) * kQuantumUs));
    }
  }
}

int RunModule(const Options& o) {
  std::string error;
  core::ModuleGeometry<double> geometry;
  FileStorage storage;
  std::unique_ptr<BusPort> port;
  ControlChannel control;
  if (!LoadGeometry(o, o.module_index, &geometry, &error) ||
      !storage.Open(o.storage, FileStorage::kDefaultSize, &error) ||
      !(port = OpenBus(o, &error)) ||
      (!o.control.empty() && !control.Open(o.control, &error))) {
    std::fprintf(stderr, "cdra-sim: %s\n", error.c_str());
    return 1;
  }
  if (o.cut_cable > geometry.cables()) {
    std::fprintf(stderr, "cdra-sim: --cut-cable: the %s module has %d cables\n",
                 o.module.c_str(), geometry.cables());
    return 2;
  }
  InstallStopHandlers();
  SignalEStop::InstallHandlers();
  SignalEStop estop;
  Simulation sim(
      geometry,
      MakePlantParams(o, o.module_index, geometry.cables(), o.start_pose),
      static_cast<uint8_t>(o.node_id), *port, storage, estop);
  if (!o.quiet) std::fprintf(stderr, "%s\n", Describe(o, sim.plant()).c_str());
  if (o.stall_at_s >= 0.0) {
    sim.StallAt(static_cast<uint64_t>(o.stall_at_s * 1e6),
                static_cast<uint64_t>(o.stall_ms * 1e3));
  }
  if (o.cut_cable > 0) {
    sim.CutAt(static_cast<uint64_t>(o.cut_at_s * 1e6), o.cut_cable - 1);
  }
  if (o.bump_at_s >= 0.0) {
    sim.BumpAt(static_cast<uint64_t>(o.bump_at_s * 1e6),
               static_cast<uint64_t>(o.bump_ms * 1e3),
               Eigen::Vector3d(o.bump_nm[0], o.bump_nm[1], o.bump_nm[2]));
  }
  ControlCommands commands;
  AddStatusCommand(
      &commands, [&] { return sim.now_us(); }, nullptr);
  Pacer pacer(o.clock_scale);
  sim.Start();
  MainLoop(
      o, {port->fd(), control.fd()}, &pacer,
      [&] {
        port->Pump();
        sim.PollFirmware();  // frames are handled when they arrive
        control.Poll([&](const std::string& c) { return commands.Handle(c); });
      },
      [&](uint64_t t) { sim.AdvanceTo(t); }, [&] { return sim.now_us(); },
      [&] {
        WriteStateFile(o.state_file,
                       StateJson(o.node_id, o.module, sim.plant()));
      });
  port->Pump();  // our last frames, for the counters
  if (!o.quiet) PrintStop(o.node_id, sim, *port, pacer);
  return 0;
}

// The module of the arm's index k: its slice of the arm's --start-pose.
std::vector<double> ArmStartPose(const Options& o, int k) {
  if (o.start_pose.empty()) return {};
  const int first[] = {0, 3, 4, 7};
  return std::vector<double>(o.start_pose.begin() + first[k],
                             o.start_pose.begin() + first[k + 1]);
}

int RunArm(const Options& o) {
  constexpr int kModules = core::kModuleCount;
  std::string error;
  std::array<FileStorage, kModules> storage;
  std::array<std::unique_ptr<BusPort>, kModules> ports;
  std::array<ArmModuleSetup, kModules> setup;
  // The chain's mounts and tool are the nominal arm's; the links' masses and
  // the gravity the truth file's where it gives them.
  core::ArmGeometry<double> chain = generated::PrototypeArm<double>();
  ControlChannel control;
  bool ok = o.truth.empty() || ReadTruthMasses(o.truth, &chain, &error);
  for (int k = 0; ok && k < kModules; ++k) {
    ArmModuleSetup& m = setup[k];
    m.node_id = static_cast<uint8_t>(generated::kRoster[k].node_id);
    ok = LoadGeometry(o, k, &m.truth_mm, &error) &&
         storage[k].Open(ForNode(o.storage, m.node_id),
                         FileStorage::kDefaultSize, &error) &&
         (ports[k] = OpenBus(o, &error)) != nullptr;
    if (!ok) break;
    m.plant = MakePlantParams(o, k, m.truth_mm.cables(), ArmStartPose(o, k));
    m.can = ports[k].get();
    m.storage = &storage[k];
  }
  if (!ok || !control.Open(o.control, &error)) {
    std::fprintf(stderr, "cdra-sim: %s\n", error.c_str());
    return 1;
  }
  InstallStopHandlers();
  SignalEStop::InstallHandlers();
  SignalEStop estop;
  ArmSimulation arm(chain, setup, estop);
  arm.plant().set_payload_kg(o.payload_kg);
  for (int k = 0; o.stall_at_s >= 0.0 && k < kModules; ++k) {
    arm.module(k).StallAt(static_cast<uint64_t>(o.stall_at_s * 1e6),
                          static_cast<uint64_t>(o.stall_ms * 1e3));
  }
  if (!o.quiet) {
    std::fprintf(stderr,
                 "cdra-sim: the coupled arm, nodes 1 2 3 (%s geometry, "
                 "%.3g kg payload), on %s, virtual clock %s, storage %s, "
                 "control %s\n",
                 o.truth.empty() ? "nominal" : "truth-file", o.payload_kg,
                 BusName(o).c_str(), ClockName(o).c_str(), o.storage.c_str(),
                 o.control.c_str());
  }
  ControlCommands commands;
  AddArmCommands(&commands, &arm.plant());
  AddStatusCommand(
      &commands, [&] { return arm.now_us(); }, &arm.plant());
  std::vector<int> fds = {control.fd()};
  for (const auto& p : ports) fds.push_back(p->fd());
  Pacer pacer(o.clock_scale);
  arm.Start();
  MainLoop(
      o, fds, &pacer,
      [&] {
        for (auto& p : ports) p->Pump();
        arm.PollFirmware();
        control.Poll([&](const std::string& c) { return commands.Handle(c); });
      },
      [&](uint64_t t) { arm.AdvanceTo(t); }, [&] { return arm.now_us(); },
      [&] {
        for (int k = 0; k < kModules; ++k) {
          const int node = setup[k].node_id;
          WriteStateFile(ForNode(o.state_file, node),
                         StateJson(node, generated::kRoster[k].name,
                                   arm.module(k).plant(), &arm.plant()));
        }
      });
  for (int k = 0; k < kModules; ++k) {
    ports[k]->Pump();
    if (!o.quiet) PrintStop(setup[k].node_id, arm.module(k), *ports[k], pacer);
  }
  return 0;
}

}  // namespace
}  // namespace cdra::sim

int main(int argc, char** argv) {
  cdra::sim::Options options;
  std::string error;
  if (!cdra::sim::ParseOptions(argc, argv, cdra::sim::DefaultRuntimeDir(),
                               &options, &error)) {
    std::fprintf(stderr, "cdra-sim: %s\n", error.c_str());
    return 2;
  }
  if (options.help) {
    std::fputs(cdra::sim::UsageText(), stdout);
    return 0;
  }
  return options.arm ? cdra::sim::RunArm(options)
                     : cdra::sim::RunModule(options);
}
