// The drive of one cable actuation unit (thesis §5.2.1: a DC servo motor
// on a servo amplifier in torque mode): the amplifier turns the commanded
// torque into a current i = tau / K_t, clipped at its current limit, and the
// motor gives K_t i, clipped at its own peak torque (saturation). The
// thesis names no ratings: the defaults leave headroom over the 0.625 N m
// that the 250 N maximum tension takes at the drum (10 mm, 4:1 belt), so
// that they bind only when a test or a user lowers them.
#ifndef CDRA_BOARDS_SIM_DRIVE_H_
#define CDRA_BOARDS_SIM_DRIVE_H_

#include <algorithm>

namespace cdra::sim {

struct DriveParams {
  double torque_constant_nm_per_a = 0.08;  // K_t
  double current_limit_a = 10.0;           // the amplifier's: 0.8 N m
  double torque_limit_nm = 0.8;            // the motor's peak torque
};

// The torque the motor produces for a command (N m at the motor).
inline double DriveTorque(const DriveParams& p, double command_nm) {
  const double current = std::clamp(command_nm / p.torque_constant_nm_per_a,
                                    -p.current_limit_a, p.current_limit_a);
  return std::clamp(p.torque_constant_nm_per_a * current, -p.torque_limit_nm,
                    p.torque_limit_nm);
}

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_DRIVE_H_
