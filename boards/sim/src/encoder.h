// The encoder on each motor (thesis §5.2.1): 4000 counts per motor
// revolution (protocol/README.md, 0x2030 sub 1), counting up as the motor
// winds cable in, unwrapped (hal.h: the board unwraps). Multi-turn
// absolute (docs/homing.md): the count is a function of the shaft's angle
// from its assembly reference (0 with the cable at its home length), so a
// sim restarted with its plant elsewhere reads where the plant is.
#ifndef CDRA_BOARDS_SIM_ENCODER_H_
#define CDRA_BOARDS_SIM_ENCODER_H_

#include <cmath>
#include <cstdint>

namespace cdra::sim {

struct Encoder {
  uint32_t counts_per_rev = 4000;

  // The count the encoder shows at motor angle `angle` (rad): whole counts
  // only, as a quadrature decoder does, with count 0 centred on angle 0 (so
  // the quantisation error is +-1/2 count, without bias).
  int32_t Counts(double angle) const {
    constexpr double kTwoPi = 6.283185307179586;
    return static_cast<int32_t>(std::lround(angle * counts_per_rev / kTwoPi));
  }
};

}  // namespace cdra::sim

#endif  // CDRA_BOARDS_SIM_ENCODER_H_
