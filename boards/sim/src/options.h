// The command line of cdra-sim (boards/sim/README.md):
//   cdra-sim --node-id N [--module shoulder|elbow|wrist]
//            [--interface udp_multicast|socketcan] [--channel NAME]
//            [--port P] [--truth FILE] [--clock realtime|fast]
//            [--clock-scale X] [--realtime] [--fast] [--storage FILE]
//            [--tension-noise N] [--seed S] [--duration S]
//            [--state-file FILE] [--start-pose ANGLES] [--homing-clamps]
//            [--stall-at S] [--stall-ms MS] [--cut-cable I --cut-at S]
//            [--bump-at S --bump-nm X,Y,Z] [--bump-ms MS]
//            [--quiet] [--help]
//   cdra-sim --arm [the same but --node-id, --module] [--payload KG]
//            [--control PATH] [--no-joint-stops] [--torque-limit NM]
//            [--torque-constant NM_PER_A] [--current-limit A]
//            [--tension-gain N_PER_V] [--tension-offset V]
#ifndef CDRA_BOARDS_SIM_OPTIONS_H_
#define CDRA_BOARDS_SIM_OPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

namespace cdra::sim {

enum class BusInterface : uint8_t { kUdpMulticast, kSocketCan };

struct Options {
  int node_id = 0;        // 1..127
  int module_index = -1;  // core::ModuleIndex
  std::string module;     // shoulder, elbow or wrist
  BusInterface interface = BusInterface::kUdpMulticast;
  std::string channel;       // multicast group or interface name
  uint16_t port = 43113;     // udp_multicast only
  std::string truth;         // truth file, empty: the nominal arm
  double clock_scale = 1.0;  // 0: --fast
  std::string storage;       // parameter storage file
  double tension_noise_n = 0.0;
  uint32_t seed = 1;
  double duration_s = 0.0;         // virtual seconds; 0: until signalled
  std::string state_file;          // true plant state, rewritten every 0.1 s
  std::vector<double> start_pose;  // rad, the plant at power-on; empty: home
  bool homing_clamps = false;
  double stall_at_s = -1.0;  // virtual s of the firmware stall; < 0: none
  double stall_ms = 50.0;    // how long the firmware stalls then
  // Safety tests (docs/safety.md): a cable cut, an external moment.
  int cut_cable = 0;            // 1..m; 0: none
  double cut_at_s = 0.0;        // virtual s
  double bump_at_s = -1.0;      // virtual s; < 0: none
  std::vector<double> bump_nm;  // N m, base axes (x, y, z)
  double bump_ms = 200.0;       // how long it acts
  bool quiet = false;
  bool help = false;
  // The coupled arm and the plant's imperfections (options.cc,
  // ParsePlantOption). With --arm, storage and state_file hold "{node}".
  bool arm = false;
  double payload_kg = 0.0;
  std::string
      control;  // control socket; default RUNTIME_DIR/arm.ctl|node-N.ctl
  bool joint_stops = true;
  double torque_limit_nm = 0.8;
  double torque_constant_nm_per_a = 0.08;
  double current_limit_a = 10.0;
  double tension_gain_n_per_v = 25.0;  // the sensors' true gain and offset
  double tension_offset_v = 0.0;
};

// `pattern` (a --storage or --state-file of --arm) with "{node}" replaced by
// the node id.
std::string ForNode(const std::string& pattern, int node_id);

// Parses argv; false with a message on a bad command line. With --help,
// true and options->help set. `env_runtime_dir` is where --storage defaults
// to (node-N.nvm inside it).
bool ParseOptions(int argc, const char* const* argv,
                  const std::string& env_runtime_dir, Options* options,
                  std::string* error);

// The directory the sim keeps its files in by default: $CDRA_SIM_DIR, else
// $XDG_RUNTIME_DIR/cdra-sim, else /tmp/cdra-sim-UID.
std::string DefaultRuntimeDir();

const char* UsageText();

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_OPTIONS_H_
