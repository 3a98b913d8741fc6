#include "cdra/app/known_moment.h"

#include "cdra/app/od_binding.h"
#include "cdra/core/gravity.h"
#include "cdra/generated/prototype_arm.h"
#include "cdra/generated/roster.h"

namespace cdra::app {
namespace {

// Where module k's coordinates start among the seven.
constexpr int kFirstJoint[core::kModuleCount] = {0, 3, 4};

int Dof(int module) { return module == core::kElbow ? 1 : 3; }

}  // namespace

uint32_t RosterPeerCobId(int self, int slot) {
  int seen = 0;
  for (int i = 0; i < generated::kRosterSize; ++i) {
    if (i == self) continue;
    if (seen++ == slot) {
      return kTpdo1Base + static_cast<uint32_t>(generated::kRoster[i].node_id);
    }
  }
  return kCobIdNotConfigured;
}

int RosterModuleOfTpdo1(uint32_t cob_id) {
  for (int i = 0; i < generated::kRosterSize; ++i) {
    if (cob_id ==
        kTpdo1Base + static_cast<uint32_t>(generated::kRoster[i].node_id)) {
      return i;
    }
  }
  return -1;
}

// The embedded arm's mounts, tool and masses: the known moment needs only
// the chain (3.35) and the masses, none of the module's cable geometry.
void KnownMoment::Configure(int self, const int (&peer_module)[kPeerSlots],
                            uint32_t timeout_us) {
  arm_ = generated::PrototypeArm<float>();
  self_ = self;
  timeout_us_ = timeout_us;
  for (int k = 0; k < kPeerSlots; ++k) peers_[k] = Peer{peer_module[k]};
  computed_ = false;
  last_ = core::WrenchVector<float>::Zero(self >= 0 ? Dof(self) : 1);
}

void KnownMoment::OnPeer(int slot, const int16_t (&angles)[3],
                         uint64_t now_us) {
  if (slot < 0 || slot >= kPeerSlots) return;
  Peer& p = peers_[slot];
  p.heard = true;
  p.last_us = now_us;
  for (int k = 0; k < 3; ++k) p.angles[k] = angles[k];
}

bool KnownMoment::Fresh(const Peer& p, uint64_t now_us) const {
  return p.heard && now_us - p.last_us <= timeout_us_;
}

void KnownMoment::SetAngles(int module, const int16_t (&a)[3]) {
  for (int k = 0; k < Dof(module); ++k) {
    joints_[kFirstJoint[module] + k] = static_cast<float>(a[k]) * kAngleUnitRad;
  }
}

KnownMoment::Output KnownMoment::Update(const int16_t (&own)[3], bool own_known,
                                        float payload_kg, bool enabled,
                                        uint64_t now_us) {
  Output out;
  out.d = core::WrenchVector<float>::Zero(last_.size());
  if (self_ < 0) return out;
  // Every module but this one must come from some fresh slot.
  bool covered[core::kModuleCount] = {};
  covered[self_] = own_known;
  for (int k = 0; k < kPeerSlots; ++k) {
    const Peer& p = peers_[k];
    const bool fresh = p.module >= 0 && p.module != self_ && Fresh(p, now_us);
    if (!fresh) out.status |= k == 0 ? kPeer1Stale : kPeer2Stale;
    if (fresh) {
      covered[p.module] = true;
      SetAngles(p.module, p.angles);
    }
  }
  if (own_known) SetAngles(self_, own);
  const bool all = covered[0] && covered[1] && covered[2];
  if (all) {
    core::ArmJoints<float> q;
    q.shoulder = core::Vec3<float>(joints_[0], joints_[1], joints_[2]);
    q.elbow = joints_[3];
    q.wrist = core::Vec3<float>(joints_[4], joints_[5], joints_[6]);
    last_ = core::KnownMoments(arm_, q, payload_kg).d[self_];
    computed_ = true;
  } else if (computed_) {
    out.status |= kMomentHeld;
  }
  if (enabled && computed_) {
    out.d = last_;
    if (all) out.status |= kCompensationApplied;
  }
  return out;
}

}  // namespace cdra::app
