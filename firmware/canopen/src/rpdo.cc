#include "cdra/canopen/rpdo.h"

#include <cstring>

#include "cdra/canopen/pdo_parameters.h"

namespace cdra::canopen {

void Rpdo::Configure(ObjectDictionary& od, uint16_t comm_index,
                     uint16_t map_index) {
  Stop();
  const PdoComm c = ReadPdoComm(od, comm_index);
  can_id_ = c.can_id;
  synchronous_ = c.synchronous;
  deadline_us_ = c.event_us;
  enabled_ =
      c.usable && map_.Resolve(od, map_index, PdoMap::Direction::kReceive);
}

Rpdo::Result Rpdo::OnFrame(const hal::CanFrame& frame, uint64_t now_us) {
  if (!enabled_ || frame.extended || frame.rtr || frame.id != can_id_) {
    return Result::kNotMine;
  }
  if (frame.dlc < map_.size()) return Result::kTooShort;
  if (frame.dlc > map_.size()) return Result::kTooLong;
  last_us_ = now_us;
  watching_ = deadline_us_ != 0;
  if (synchronous_) {
    std::memcpy(buffer_, frame.data, map_.size());
    buffered_ = true;
    return Result::kBuffered;
  }
  map_.Unpack(frame.data);
  return Result::kWritten;
}

bool Rpdo::OnSync() {
  if (!buffered_) return false;
  map_.Unpack(buffer_);
  buffered_ = false;
  return true;
}

bool Rpdo::DeadlineMissed(uint64_t now_us) {
  if (!watching_ || now_us - last_us_ < deadline_us_) return false;
  watching_ = false;
  return true;
}

void Rpdo::Stop() {
  buffered_ = false;
  watching_ = false;
}

}  // namespace cdra::canopen
