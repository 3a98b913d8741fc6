// One transmit PDO (CiA 301 §7.2.2, communication parameters 0x1800+n,
// mapping 0x1A00+n). Type 0 is sent at the SYNC after an application
// event; 1-240 at every n-th SYNC; 254 and 255 on an application event or
// when the event timer (sub 5, ms) expires, never sooner than the inhibit
// time (sub 3, 100 us) after the previous one. The values are sampled when
// the frame is built.
#ifndef CDRA_CANOPEN_TPDO_H_
#define CDRA_CANOPEN_TPDO_H_

#include <cstdint>

#include "cdra/canopen/object_dictionary.h"
#include "cdra/canopen/pdo_map.h"
#include "cdra/hal/hal.h"

namespace cdra::canopen {

class Tpdo {
 public:
  // Reads the PDO's parameters from `od`; an invalid COB-ID, an
  // unsupported type or an unresolvable mapping leaves it disabled.
  void Configure(ObjectDictionary& od, uint16_t comm_index, uint16_t map_index);
  bool enabled() const { return enabled_; }

  // Entering operational: SYNC counting restarts, and an event-driven PDO
  // is sent once so the consumer starts from current values.
  void Start(uint64_t now_us);
  // An application event (a value changed).
  void Trigger() { pending_ = true; }
  // A SYNC: true if this PDO is to be sent now.
  bool OnSync();
  // Event-driven: true if this PDO is to be sent now.
  bool Due(uint64_t now_us);
  // Builds the frame and notes the transmission time.
  void Build(uint64_t now_us, hal::CanFrame* frame);

 private:
  bool event_driven() const { return !synchronous_; }

  PdoMap map_;
  bool enabled_ = false;
  uint32_t can_id_ = 0;
  bool synchronous_ = false;
  uint8_t sync_period_ = 0;  // 0: acyclic
  uint8_t sync_count_ = 0;
  uint64_t inhibit_us_ = 0;
  uint64_t event_us_ = 0;
  uint64_t last_sent_us_ = 0;
  bool sent_any_ = false;
  uint64_t next_event_us_ = 0;
  bool pending_ = false;
};

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_TPDO_H_
