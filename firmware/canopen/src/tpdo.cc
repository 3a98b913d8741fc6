#include "cdra/canopen/tpdo.h"

#include "cdra/canopen/pdo_parameters.h"

namespace cdra::canopen {

void Tpdo::Configure(ObjectDictionary& od, uint16_t comm_index,
                     uint16_t map_index) {
  const PdoComm c = ReadPdoComm(od, comm_index);
  can_id_ = c.can_id;
  synchronous_ = c.synchronous;
  sync_period_ = synchronous_ ? c.type : 0;
  inhibit_us_ = c.inhibit_us;
  event_us_ = c.event_us;
  enabled_ =
      c.usable && map_.Resolve(od, map_index, PdoMap::Direction::kTransmit);
  sync_count_ = 0;
  pending_ = false;
}

void Tpdo::Start(uint64_t now_us) {
  sync_count_ = 0;
  sent_any_ = false;
  pending_ = event_driven();
  next_event_us_ = now_us + event_us_;
}

bool Tpdo::OnSync() {
  if (!enabled_ || !synchronous_) return false;
  if (sync_period_ == 0) {
    const bool send = pending_;
    pending_ = false;
    return send;
  }
  if (++sync_count_ < sync_period_) return false;
  sync_count_ = 0;
  return true;
}

bool Tpdo::Due(uint64_t now_us) {
  if (!enabled_ || !event_driven()) return false;
  if (event_us_ != 0 && now_us >= next_event_us_) pending_ = true;
  if (!pending_) return false;
  return !sent_any_ || now_us - last_sent_us_ >= inhibit_us_;
}

void Tpdo::Build(uint64_t now_us, hal::CanFrame* frame) {
  *frame = hal::CanFrame{};
  frame->id = can_id_;
  frame->dlc = map_.size();
  map_.Pack(frame->data);
  last_sent_us_ = now_us;
  sent_any_ = true;
  pending_ = false;
  // The event timer restarts with every transmission.
  next_event_us_ = now_us + event_us_;
}

}  // namespace cdra::canopen
