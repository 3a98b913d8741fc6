// The known moment of gravity and payload on this module (docs/control.md,
// "Gravity and payload"): from the arm's seven joint angles, this module's
// own and the two others' as their TPDO1s (statusword, joint angles) put
// them on the bus, received as RPDO2 and RPDO3 (peer slots 1 and 2).
//
// Which module a slot listens to is its RPDO's COB-ID, 0x180 + the peer's
// node id; left at the EDS default (0x80000000, not configured) it is filled
// at reset from the module roster: the other modules in roster order, at
// their roster node ids.
//
// Stale peers: a slot whose TPDO1 has not come for the peer timeout (0x2114)
// is stale. The known moment then holds its last value rather than drop to
// zero: under a payload a sudden zero would let the arm sag until the law's
// integral action found the load again, while the peer, silent, is most
// likely holding still (a module that stops sending has lost the bus or its
// power, which its own faults handle). Before every angle has been known
// once, the known moment is zero. Both cases show in 0x2207.
#ifndef CDRA_APP_KNOWN_MOMENT_H_
#define CDRA_APP_KNOWN_MOMENT_H_

#include <cstdint>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/null_space.h"
#include "cdra/core/types.h"

namespace cdra::app {

inline constexpr int kPeerSlots = 2;
inline constexpr uint32_t kCobIdNotConfigured = 0x80000000u;
inline constexpr uint32_t kTpdo1Base = 0x180u;

// 0x2207's bits.
enum KnownMomentStatus : uint8_t {
  kPeer1Stale = 1u << 0,  // slot 1's angles stale or never received
  kPeer2Stale = 1u << 1,
  kMomentHeld = 1u << 2,           // held at its last value: a peer is stale
  kCompensationApplied = 1u << 3,  // 0x2111 = 1 and every angle known
};

// The COB-ID of peer slot `slot` (0-based) for the module with roster index
// `self`: 0x180 + the node id of the roster's module other than `self`
// numbered `slot`; kCobIdNotConfigured if there is none.
uint32_t RosterPeerCobId(int self, int slot);
// The roster index of the module whose TPDO1 has this COB-ID, -1 if none.
int RosterModuleOfTpdo1(uint32_t cob_id);

class KnownMoment {
 public:
  struct Output {
    core::WrenchVector<float> d;  // for ModuleController::set_known_moment
    uint8_t status = 0;           // KnownMomentStatus bits
  };

  // `self`: this module's roster index (-1: no arm module, nothing known);
  // `peer_module[k]`: the roster index slot k listens to (-1: none).
  void Configure(int self, const int (&peer_module)[kPeerSlots],
                 uint32_t timeout_us);
  // A TPDO1 of slot `slot` arrived: its joint angles, 0.0001 rad.
  void OnPeer(int slot, const int16_t (&angles)[3], uint64_t now_us);
  // The moment at this SYNC: own angles (0.0001 rad, 0x2202, valid when
  // `own_known`), the payload (kg), 0x2111.
  Output Update(const int16_t (&own)[3], bool own_known, float payload_kg,
                bool enabled, uint64_t now_us);

 private:
  struct Peer {
    int module = -1;
    bool heard = false;
    uint64_t last_us = 0;
    int16_t angles[3] = {};
  };

  bool Fresh(const Peer& p, uint64_t now_us) const;
  void SetAngles(int module, const int16_t (&a)[3]);

  core::ArmGeometry<float> arm_;
  int self_ = -1;
  Peer peers_[kPeerSlots];
  uint32_t timeout_us_ = 0;
  float joints_[7] = {};  // shoulder phi, theta, sigma; alpha; wrist
  bool computed_ = false;
  core::WrenchVector<float> last_;
};

}  // namespace cdra::app

#endif  // CDRA_APP_KNOWN_MOMENT_H_
