#include "options.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "cdra/core/arm_geometry.h"
#include "cdra/generated/roster.h"
#include "roster.h"

namespace cdra::sim {
namespace {

bool ParseDouble(const std::string& s, double* out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
    return false;
  *out = v;
  return true;
}

// The options of the coupled arm and the plant's imperfections: true if
// `arg` is one of them (then *ok says whether its value was good).
bool ParsePlantOption(const std::string& arg, const std::string& value,
                      Options* o, bool* ok, std::string* error) {
  struct Number {
    const char* name;
    double* target;
    double lo;  // smallest value allowed
    bool open;  // lo itself excluded
    const char* unit;
  };
  const Number numbers[] = {
      {"--payload", &o->payload_kg, 0.0, false, "kg"},
      {"--torque-limit", &o->torque_limit_nm, 0.0, true, "N m"},
      {"--torque-constant", &o->torque_constant_nm_per_a, 0.0, true, "N m/A"},
      {"--current-limit", &o->current_limit_a, 0.0, true, "A"},
      {"--tension-gain", &o->tension_gain_n_per_v, 0.0, true, "N/V"},
      {"--tension-offset", &o->tension_offset_v, -1e9, false, "V"},
  };
  *ok = true;
  if (arg == "--control") {
    o->control = value;
    *ok = !value.empty();
    if (!*ok) *error = "--control needs a path";
    return true;
  }
  for (const Number& n : numbers) {
    if (arg != n.name) continue;
    double x = 0.0;
    *ok = ParseDouble(value, &x) && (n.open ? x > n.lo : x >= n.lo);
    if (*ok) {
      *n.target = x;
    } else {
      *error = arg + " must be a number" +
               (n.lo > -1e9 ? std::string(n.open ? " > 0" : " >= 0") : "") +
               " (" + n.unit + "), not '" + value + "'";
    }
    return true;
  }
  return false;
}

bool ParseLong(const std::string& s, long lo, long hi, long* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 0);
  if (s.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) return false;
  *out = v;
  return true;
}

// The checks and defaults of --arm.
bool FinishArmOptions(const std::string& env_runtime_dir, Options* o,
                      std::string* error) {
  constexpr int kArmJoints = 7;
  if (o->node_id != 0 || o->module_index >= 0) {
    *error = "--arm runs nodes 1, 2 and 3: no --node-id or --module";
    return false;
  }
  if (!o->start_pose.empty() && o->start_pose.size() != kArmJoints) {
    *error =
        "--start-pose of the arm takes 7 angles "
        "(phi,theta,sigma,alpha,phi,theta,sigma), not " +
        std::to_string(o->start_pose.size());
    return false;
  }
  const std::string node = "{node}";
  if (o->storage.empty())
    o->storage = env_runtime_dir + "/node-" + node + ".nvm";
  if (o->storage.find(node) == std::string::npos ||
      (!o->state_file.empty() &&
       o->state_file.find(node) == std::string::npos)) {
    *error =
        "with --arm, --storage and --state-file name one file per node: "
        "put {node} in them (e.g. node-{node}.nvm)";
    return false;
  }
  if (o->control.empty()) o->control = env_runtime_dir + "/arm.ctl";
  if (o->channel.empty()) {
    o->channel =
        o->interface == BusInterface::kSocketCan ? "vcan0" : "239.74.163.2";
  }
  return true;
}

// The safety tests' options (--cut-cable, --cut-at, --bump-at, --bump-nm,
// --bump-ms): true if `arg` is one of them, *error set if its value is bad.
bool ParseSafetyTestOption(const std::string& arg, const std::string& value,
                           Options* o, std::string* error) {
  long n = 0;
  double x = 0.0;
  if (arg == "--cut-cable") {
    if (!ParseLong(value, 1, 8, &n)) {
      *error = "--cut-cable must be a cable number 1..8, not '" + value + "'";
    }
    o->cut_cable = static_cast<int>(n);
  } else if (arg == "--cut-at" || arg == "--bump-at") {
    if (!ParseDouble(value, &x) || x < 0.0) {
      *error = arg + " must be a number of seconds >= 0, not '" + value + "'";
    }
    (arg == "--cut-at" ? o->cut_at_s : o->bump_at_s) = x;
  } else if (arg == "--bump-ms") {
    if (!ParseDouble(value, &x) || x <= 0.0) {
      *error = "--bump-ms must be a positive number of ms, not '" + value + "'";
    }
    o->bump_ms = x;
  } else if (arg == "--bump-nm") {
    o->bump_nm.clear();
    std::string word;
    bool ok = true;
    for (size_t at = 0; ok && at <= value.size(); ++at) {
      if (at < value.size() && value[at] != ',') {
        word += value[at];
        continue;
      }
      ok = ParseDouble(word, &x);
      if (ok) o->bump_nm.push_back(x);
      word.clear();
    }
    if (!ok || o->bump_nm.size() != 3) {
      *error =
          "--bump-nm must be a moment in N m as 'x,y,z', not '" + value + "'";
    }
  } else {
    return false;
  }
  return true;
}

}  // namespace

std::string ForNode(const std::string& pattern, int node_id) {
  std::string out = pattern;
  const std::string node = "{node}";
  for (size_t at; (at = out.find(node)) != std::string::npos;) {
    out.replace(at, node.size(), std::to_string(node_id));
  }
  return out;
}

const char* UsageText() {
  return R"(usage: cdra-sim --node-id N [options]

One simulated cdra module controller: the real firmware application against
a plant model (motors, belt and drum, elastic cables, the module platform),
on a virtual CAN bus. See boards/sim/README.md.

  --node-id N            CANopen node id, 1..127 (1 shoulder, 2 elbow, 3 wrist)
  --module M             shoulder, elbow or wrist: the plant's module
                         (default: from the node id)
  --interface I          udp_multicast (default) or socketcan
  --channel NAME         udp_multicast: IPv4 group (default 239.74.163.2);
                         socketcan: interface (default vcan0)
  --port P               udp_multicast port (default 43113)
  --truth FILE           true geometry of the plant (a truth file; see
                         boards/sim/arm_to_truth.py); default: the nominal arm
  --clock realtime|fast  pace virtual time by the wall clock (default) or
                         run as fast as possible
  --clock-scale X        virtual time runs X times wall time (default 1)
  --realtime, --fast     the same as --clock realtime / --clock fast
  --storage FILE         the parameter storage file (default:
                         RUNTIME_DIR/node-N.nvm, RUNTIME_DIR from
                         $CDRA_SIM_DIR, else $XDG_RUNTIME_DIR/cdra-sim, else
                         /tmp/cdra-sim-UID)
  --tension-noise N      tension sensor noise, standard deviation in N
  --seed S               seed of the sensor noise (default 1)
  --duration S           stop after S seconds of virtual time
  --state-file FILE      write the true plant state (JSON) there every 0.1 s
                         of virtual time
  --start-pose ANGLES    the plant's pose at power-on, rad: 'alpha' or
                         'phi,theta,sigma' (default: home); the absolute
                         encoders read that pose
  --homing-clamps        the homing clamps on (shoulder, wrist: the tilt
                         held at theta = 0, the twist free) and the elbow's
                         hard stop at alpha = 0
  --stall-at S           a test of the loop-overrun fault: at S seconds of
                         virtual time the firmware stops running (its control
                         step stalls) for --stall-ms while the plant goes on
  --stall-ms MS          the stall's length in ms of virtual time (default 50)
  --cut-cable I          a test of the lost-cable behaviour: cable I (1..m)
                         is cut at --cut-at seconds of virtual time (default
                         0) and carries nothing from then on
  --cut-at S             when that cable is cut
  --bump-at S            a test of the collision check: at S seconds of
                         virtual time an external moment --bump-nm acts on
                         the platform for --bump-ms
  --bump-nm X,Y,Z        that moment, N m in the module's base axes (the
                         elbow feels only Y); required with --bump-at
  --bump-ms MS           how long it acts, ms of virtual time (default 200)
  --quiet                no start and stop messages on stderr
  --help                 this text

The coupled arm and the plant's imperfections:
  --arm                  the three module controllers of the arm (nodes 1, 2,
                         3) in this one process, each on its own bus socket,
                         their plants coupled by gravity (no --node-id or
                         --module; --storage and --state-file then name one
                         file per node with {node} in them; --start-pose
                         takes the 7 angles phi,theta,sigma,alpha,phi,theta,
                         sigma)
  --payload KG           the payload at the tool tip at start (default 0;
                         --arm only; change it while running: cdra sim payload)
  --control PATH         the runtime control socket (UNIX datagrams; default
                         RUNTIME_DIR/arm.ctl with --arm, none otherwise)
  --no-joint-stops       no joint stops at the joint limits
  --torque-limit NM      the motors' peak torque (default 0.8 N m)
  --torque-constant K    the motors' torque constant (default 0.08 N m/A)
  --current-limit A      the amplifiers' current limit (default 10 A)
  --tension-gain G       the tension sensors' true gain (default 25 N/V, the
                         firmware's calibration)
  --tension-offset U     the tension sensors' true offset (default 0 V)

Signals: SIGTERM, SIGINT stop cleanly; SIGUSR1 presses the e-stop, SIGUSR2
releases it.
)";
}

std::string DefaultRuntimeDir() {
  if (const char* dir = std::getenv("CDRA_SIM_DIR"); dir && *dir) return dir;
  if (const char* dir = std::getenv("XDG_RUNTIME_DIR"); dir && *dir) {
    return std::string(dir) + "/cdra-sim";
  }
  return "/tmp/cdra-sim-" + std::to_string(getuid());
}

bool ParseOptions(int argc, const char* const* argv,
                  const std::string& env_runtime_dir, Options* o,
                  std::string* error) {
  bool have_channel = false;
  for (int k = 1; k < argc; ++k) {
    std::string arg = argv[k];
    std::string value;
    bool inline_value = false;
    if (const size_t eq = arg.find('=');
        arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      inline_value = true;
    }
    if (arg == "--help" || arg == "-h" || arg == "--realtime" ||
        arg == "--fast" || arg == "--quiet" || arg == "--homing-clamps" ||
        arg == "--arm" || arg == "--no-joint-stops") {
      if (inline_value) {
        *error = arg + " takes no value";
        return false;
      }
      if (arg == "--help" || arg == "-h") {
        o->help = true;
        return true;
      }
      if (arg == "--quiet") {
        o->quiet = true;
      } else if (arg == "--homing-clamps") {
        o->homing_clamps = true;
      } else if (arg == "--arm") {
        o->arm = true;
      } else if (arg == "--no-joint-stops") {
        o->joint_stops = false;
      } else {
        o->clock_scale = arg == "--fast" ? 0.0 : 1.0;
      }
      continue;
    }
    static const char* const kWithValue[] = {
        "--node-id",        "--module",
        "--interface",      "--channel",
        "--port",           "--truth",
        "--clock",          "--clock-scale",
        "--storage",        "--tension-noise",
        "--seed",           "--duration",
        "--state-file",     "--start-pose",
        "--stall-at",       "--stall-ms",
        "--payload",        "--control",
        "--torque-limit",   "--torque-constant",
        "--current-limit",  "--tension-gain",
        "--tension-offset", "--cut-cable",
        "--cut-at",         "--bump-at",
        "--bump-nm",        "--bump-ms"};
    bool known = false;
    for (const char* name : kWithValue) known = known || arg == name;
    if (!known) {
      *error = "unknown option '" + arg + "' (see --help)";
      return false;
    }
    if (!inline_value) {
      if (k + 1 >= argc) {
        *error = arg + " needs a value";
        return false;
      }
      value = argv[++k];
    }
    if (ParseSafetyTestOption(arg, value, o, error)) {
      if (!error->empty()) return false;
      continue;
    }
    long n = 0;
    double x = 0.0;
    if (bool ok = true; ParsePlantOption(arg, value, o, &ok, error)) {
      if (!ok) return false;
    } else if (arg == "--node-id") {
      if (!ParseLong(value, 1, 127, &n)) {
        *error = "--node-id must be 1..127, not '" + value + "'";
        return false;
      }
      o->node_id = static_cast<int>(n);
    } else if (arg == "--module") {
      o->module_index = ModuleIndexByName(value);
      if (o->module_index < 0) {
        *error = "--module must be " + ModuleNames(", ", " or ") + ", not '" +
                 value + "'";
        return false;
      }
    } else if (arg == "--interface") {
      if (value == "udp_multicast") {
        o->interface = BusInterface::kUdpMulticast;
      } else if (value == "socketcan") {
        o->interface = BusInterface::kSocketCan;
      } else {
        *error = "--interface must be udp_multicast or socketcan, not '" +
                 value + "'";
        return false;
      }
    } else if (arg == "--channel") {
      if (value.empty()) {
        *error = "--channel needs a name";
        return false;
      }
      o->channel = value;
      have_channel = true;
    } else if (arg == "--port") {
      if (!ParseLong(value, 1, 65535, &n)) {
        *error = "--port must be 1..65535, not '" + value + "'";
        return false;
      }
      o->port = static_cast<uint16_t>(n);
    } else if (arg == "--truth") {
      o->truth = value;
    } else if (arg == "--clock") {
      if (value == "realtime") {
        o->clock_scale = 1.0;
      } else if (value == "fast") {
        o->clock_scale = 0.0;
      } else {
        *error = "--clock must be realtime or fast, not '" + value + "'";
        return false;
      }
    } else if (arg == "--clock-scale") {
      if (!ParseDouble(value, &x) || x <= 0.0) {
        *error = "--clock-scale must be a positive number, not '" + value + "'";
        return false;
      }
      o->clock_scale = x;
    } else if (arg == "--storage") {
      o->storage = value;
    } else if (arg == "--tension-noise") {
      if (!ParseDouble(value, &x) || x < 0.0) {
        *error =
            "--tension-noise must be a number >= 0 (N), not '" + value + "'";
        return false;
      }
      o->tension_noise_n = x;
    } else if (arg == "--seed") {
      if (!ParseLong(value, 0, 0xFFFFFFFFL, &n)) {
        *error = "--seed must be 0..4294967295, not '" + value + "'";
        return false;
      }
      o->seed = static_cast<uint32_t>(n);
    } else if (arg == "--duration") {
      if (!ParseDouble(value, &x) || x <= 0.0) {
        *error = "--duration must be a positive number of seconds, not '" +
                 value + "'";
        return false;
      }
      o->duration_s = x;
    } else if (arg == "--state-file") {
      o->state_file = value;
    } else if (arg == "--start-pose") {
      o->start_pose.clear();
      std::string word;
      bool ok = !value.empty();
      for (size_t at = 0; ok && at <= value.size(); ++at) {
        if (at < value.size() && value[at] != ',') {
          word += value[at];
          continue;
        }
        ok = ParseDouble(word, &x) && std::fabs(x) <= 3.15;
        if (ok) o->start_pose.push_back(x);
        word.clear();
      }
      if (!ok) {
        *error =
            "--start-pose must be angles in rad separated by commas "
            "('alpha' or 'phi,theta,sigma'), not '" +
            value + "'";
        return false;
      }
    } else if (arg == "--stall-at") {
      if (!ParseDouble(value, &x) || x < 0.0) {
        *error =
            "--stall-at must be a number of seconds >= 0, not '" + value + "'";
        return false;
      }
      o->stall_at_s = x;
    } else if (arg == "--stall-ms") {
      if (!ParseDouble(value, &x) || x <= 0.0) {
        *error =
            "--stall-ms must be a positive number of ms, not '" + value + "'";
        return false;
      }
      o->stall_ms = x;
    }
  }
  if (o->arm) return FinishArmOptions(env_runtime_dir, o, error);
  if (o->payload_kg != 0.0) {
    *error = "--payload needs --arm (a module alone has no tool tip)";
    return false;
  }
  if (o->node_id == 0) {
    *error = "--node-id is required (see --help)";
    return false;
  }
  if (o->module_index < 0) {
    o->module_index = ModuleIndexByNodeId(o->node_id);
    if (o->module_index < 0) {
      *error =
          "--module is required for node ids other than " + DefaultNodeIds();
      return false;
    }
  }
  o->module = generated::kRoster[o->module_index].name;
  const size_t dof = o->module_index == core::kElbow ? 1 : 3;
  if (!o->start_pose.empty() && o->start_pose.size() != dof) {
    *error = "--start-pose of the " + o->module + " takes " +
             std::to_string(dof) + " angle(s), not " +
             std::to_string(o->start_pose.size());
    return false;
  }
  if (o->bump_at_s >= 0.0 && o->bump_nm.empty()) {
    *error = "--bump-at needs --bump-nm X,Y,Z";
    return false;
  }
  if (!have_channel) {
    o->channel =
        o->interface == BusInterface::kSocketCan ? "vcan0" : "239.74.163.2";
  }
  if (o->storage.empty()) {
    o->storage =
        env_runtime_dir + "/node-" + std::to_string(o->node_id) + ".nvm";
  }
  return true;
}

}  // namespace cdra::sim
