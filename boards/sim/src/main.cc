// cdra-sim: one module controller of the cdra arm, simulated. The real
// firmware application runs against a plant model on a virtual CAN bus
// (SocketCAN or python-can's udp_multicast) and a virtual clock. Usage:
// options.h, boards/sim/README.md.
#include <poll.h>
#include <signal.h>
#include <time.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "bus_port.h"
#include "cdra/generated/prototype_arm.h"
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

bool LoadGeometry(const Options& o, core::ModuleGeometry<double>* g,
                  std::string* error) {
  if (o.truth.empty()) {
    *g = generated::PrototypeArm<double>().module[o.module_index];
    return true;
  }
  return ReadTruthFile(o.truth, o.module, g, error);
}

PlantParams MakePlantParams(const Options& o, int cables) {
  PlantParams p;
  p.platform = DefaultPlatform(o.module_index);
  p.seed = o.seed;
  TensionSensorParams sensor;
  sensor.noise_n = o.tension_noise_n;
  p.sensors.assign(cables, sensor);
  p.start_joints = o.start_pose;
  p.homing_clamps = o.homing_clamps;
  return p;
}

// Sleeps until wall time `deadline_us` or until the bus has a frame.
void Wait(const BusPort& port, uint64_t deadline_us) {
  const uint64_t now = WallMicros();
  if (deadline_us <= now) return;
  const uint64_t us = deadline_us - now;
  timespec timeout = {static_cast<time_t>(us / 1000000u),
                      static_cast<long>(us % 1000000u) * 1000};
  pollfd fd = {port.fd(), POLLIN, 0};
  ppoll(&fd, 1, &timeout, nullptr);
}

std::string Describe(const Options& o, const ModulePlant& plant) {
  char text[512];
  char clock[32] = "fast";
  if (o.clock_scale > 0.0)
    std::snprintf(clock, sizeof(clock), "x%g", o.clock_scale);
  std::snprintf(
      text, sizeof(text),
      "cdra-sim: node %d, %s module (%d cables, %s geometry), on %s %s%s, "
      "virtual clock %s, storage %s",
      o.node_id, o.module.c_str(), plant.cables(),
      o.truth.empty() ? "nominal" : "truth-file",
      o.interface == BusInterface::kSocketCan ? "socketcan" : "udp_multicast",
      o.channel.c_str(),
      o.interface == BusInterface::kSocketCan
          ? ""
          : (":" + std::to_string(o.port)).c_str(),
      clock, o.storage.c_str());
  return text;
}

int Run(const Options& o) {
  std::string error;
  core::ModuleGeometry<double> geometry;
  FileStorage storage;
  std::unique_ptr<BusPort> port;
  if (!LoadGeometry(o, &geometry, &error) ||
      !storage.Open(o.storage, FileStorage::kDefaultSize, &error) ||
      !(port = OpenBus(o, &error))) {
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
  Simulation sim(geometry, MakePlantParams(o, geometry.cables()),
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
  Pacer pacer(o.clock_scale);
  pacer.Anchor(WallMicros(), sim.now_us());
  sim.Start();
  const uint64_t end_us = o.duration_s > 0.0
                              ? static_cast<uint64_t>(o.duration_s * 1e6)
                              : UINT64_MAX;
  uint64_t next_state_us = 0;
  while (!g_stop && sim.now_us() < end_us) {
    port->Pump();
    sim.PollFirmware();  // frames are handled when they arrive
    uint64_t target = pacer.paced() ? pacer.Due(WallMicros(), sim.now_us())
                                    : sim.now_us() + kQuantumUs;
    if (target > end_us) target = end_us;
    sim.AdvanceTo(target);
    if (!o.state_file.empty() && sim.now_us() >= next_state_us) {
      WriteStateFile(o.state_file, StateJson(o.node_id, o.module, sim.plant()));
      next_state_us = sim.now_us() + kStatePeriodUs;
    }
    if (pacer.paced()) {
      Wait(*port, pacer.WallAt((sim.now_us() / kQuantumUs + 1) * kQuantumUs));
    }
  }
  port->Pump();  // our last frames, for the counters
  if (!o.quiet) {
    const BusStats& s = port->stats();
    std::fprintf(stderr,
                 "cdra-sim: node %d stopped at %.3f s of virtual time; frames "
                 "sent %llu (%llu failed), received %llu, ignored %llu, "
                 "malformed %llu, overflowed %llu; fell behind the clock %u "
                 "times; scheduler overruns %u\n",
                 o.node_id, static_cast<double>(sim.now_us()) * 1e-6,
                 static_cast<unsigned long long>(s.sent),
                 static_cast<unsigned long long>(s.send_failed),
                 static_cast<unsigned long long>(s.received),
                 static_cast<unsigned long long>(s.ignored),
                 static_cast<unsigned long long>(s.malformed),
                 static_cast<unsigned long long>(s.overflowed), pacer.slips(),
                 sim.app().scheduler().TotalOverruns());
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
  return cdra::sim::Run(options);
}
