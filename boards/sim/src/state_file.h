// The plant's true state as one JSON object (--state-file), for tests and
// users to compare with what the firmware reports over the bus:
//   {"node_id": 1, "module": "shoulder", "time_s": 1.2,
//    "joints_rad": [...], "lengths_mm": [...], "free_lengths_mm": [...],
//    "tensions_n": [...], "torques_nm": [...]}
// joints_rad: alpha, or (phi, theta, sigma) (Tilt-&-Torsion, §3.3.1);
// lengths_mm: attachment point to attachment point; free_lengths_mm: the
// unstretched cable off the drum; torques_nm: the drives' commands,
// applied_torques_nm: what the motors produce of them (drive.h: current
// limit, saturation); gravity_moment_nm: the coupled arm's gravity moment
// on the platform (base axes, about the joint centre; zero for a module
// alone). In the coupled arm (--arm) also
//   "payload_kg": 2, "tool_pose": {"position_mm": [x, y, z],
//                                  "rotation": [[...], [...], [...]]}
// the true tool pose T_OF (3.35) of the three true platform rotations, in
// the arm's base frame {O} (the rotation's rows).
// Replaced atomically (write, then rename), so a reader never sees half.
#ifndef CDRA_BOARDS_SIM_STATE_FILE_H_
#define CDRA_BOARDS_SIM_STATE_FILE_H_

#include <string>

#include "arm_plant.h"
#include "module_plant.h"

namespace cdra::sim {

// `arm`: the coupled arm the plant is part of, or null.
std::string StateJson(int node_id, const std::string& module,
                      const ModulePlant& plant, const ArmPlant* arm = nullptr);

bool WriteStateFile(const std::string& path, const std::string& json);

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_STATE_FILE_H_
