// PDO communication parameter sub-indices (CiA 301 §7.5.2.35/36),
// transmission types, and the reading of a PDO's communication parameters,
// shared by receive and transmit PDOs.
#ifndef CDRA_CANOPEN_PDO_PARAMETERS_H_
#define CDRA_CANOPEN_PDO_PARAMETERS_H_

#include <cstdint>

#include "cdra/canopen/cob_id.h"
#include "cdra/canopen/object_dictionary.h"

namespace cdra::canopen {

inline constexpr uint16_t kRpdoCommBase = 0x1400;
inline constexpr uint16_t kRpdoMapBase = 0x1600;
inline constexpr uint16_t kTpdoCommBase = 0x1800;
inline constexpr uint16_t kTpdoMapBase = 0x1A00;
inline constexpr uint16_t kPdoRange = 0x200;  // 512 PDOs per direction

inline constexpr uint8_t kPdoCobIdSub = 1;
inline constexpr uint8_t kPdoTypeSub = 2;
inline constexpr uint8_t kPdoInhibitSub = 3;     // 100 us units, TPDO
inline constexpr uint8_t kPdoEventTimerSub = 5;  // ms

// Transmission types 0 (acyclic) and 1-240 (every n-th SYNC) are
// synchronous; 254 and 255 event-driven. 252 and 253 (on RTR) are not
// supported: this node does not serve remote frames.
inline constexpr uint8_t kPdoMaxSyncType = 240;
inline constexpr uint8_t kPdoEventManufacturer = 254;
inline constexpr uint8_t kPdoEventProfile = 255;

constexpr bool PdoTypeSupported(uint8_t type) {
  return type <= kPdoMaxSyncType || type >= kPdoEventManufacturer;
}

// One PDO's communication parameters (0x1400 + n or 0x1800 + n), as read.
struct PdoComm {
  uint32_t can_id;
  uint8_t type;
  bool synchronous;     // transmission type 0-240
  bool usable;          // COB-ID valid, 11-bit, transmission type supported
  uint64_t inhibit_us;  // sub 3 (TPDO), 100 us units
  uint64_t event_us;    // sub 5: the TPDO's period, the RPDO's deadline
};

inline PdoComm ReadPdoComm(const ObjectDictionary& od, uint16_t comm_index) {
  const uint32_t cob_id =
      od.Get<uint32_t>(comm_index, kPdoCobIdSub, kCobIdInvalid);
  const uint8_t type =
      od.Get<uint8_t>(comm_index, kPdoTypeSub, kPdoEventProfile);
  PdoComm c;
  c.can_id = CanId(cob_id);
  c.type = type;
  c.synchronous = type <= kPdoMaxSyncType;
  c.usable = CobIdValid(cob_id) && (cob_id & kCobIdExtended) == 0 &&
             PdoTypeSupported(type);
  c.inhibit_us =
      uint64_t{od.Get<uint16_t>(comm_index, kPdoInhibitSub, 0)} * 100;
  c.event_us =
      uint64_t{od.Get<uint16_t>(comm_index, kPdoEventTimerSub, 0)} * 1000;
  return c;
}

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_PDO_PARAMETERS_H_
