// One receive PDO (CiA 301 §7.2.2, communication parameters 0x1400+n,
// mapping 0x1600+n). Transmission types 0-240 are synchronous: the data is
// held and written at the next SYNC; 254 and 255 write on reception. The
// event timer (sub 5), when set, is a deadline: an RPDO missing for that
// long after the last one raises EMCY 0x8250.
//
// Length: a frame shorter than the mapping is not processed and raises
// EMCY 0x8210 (PDO not processed due to length error); a longer one is not
// processed either and raises 0x8220 (PDO length exceeded): CiA 301 would
// allow using its first bytes, but a controller should not act on a
// malformed setpoint.
#ifndef CDRA_CANOPEN_RPDO_H_
#define CDRA_CANOPEN_RPDO_H_

#include <cstdint>

#include "cdra/canopen/object_dictionary.h"
#include "cdra/canopen/pdo_map.h"
#include "cdra/hal/hal.h"

namespace cdra::canopen {

class Rpdo {
 public:
  enum class Result : uint8_t {
    kNotMine,
    kWritten,   // values are in the dictionary
    kBuffered,  // synchronous: written at the next SYNC
    kTooShort,
    kTooLong,
  };

  // Reads the PDO's parameters from `od`; an invalid COB-ID or an
  // unresolvable mapping leaves it disabled.
  void Configure(ObjectDictionary& od, uint16_t comm_index, uint16_t map_index);
  bool enabled() const { return enabled_; }

  Result OnFrame(const hal::CanFrame& frame, uint64_t now_us);
  // Writes the data buffered since the last SYNC; true if there was some.
  bool OnSync();
  // True once when the deadline (event timer) has passed.
  bool DeadlineMissed(uint64_t now_us);
  // Forgets buffered data and the deadline (leaving operational).
  void Stop();

 private:
  PdoMap map_;
  bool enabled_ = false;
  uint32_t can_id_ = 0;
  bool synchronous_ = false;
  uint64_t deadline_us_ = 0;  // event timer; 0: none
  uint64_t last_us_ = 0;
  bool watching_ = false;  // a frame was seen and the deadline not missed
  bool buffered_ = false;
  uint8_t buffer_[8] = {};
};

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_RPDO_H_
