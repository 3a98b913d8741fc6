#include "cdra/canopen/node.h"

#include <cstring>

#include "cdra/canopen/cob_id.h"
#include "cdra/canopen/pdo_parameters.h"

namespace cdra::canopen {
namespace {

// Communication profile objects the node acts on (CiA 301 §7.5.2).
constexpr uint16_t kErrorFieldIndex = 0x1003;
constexpr uint16_t kSyncCobIdIndex = 0x1005;
constexpr uint16_t kStoreIndex = 0x1010;
constexpr uint16_t kRestoreIndex = 0x1011;
constexpr uint16_t kEmcyCobIdIndex = 0x1014;
constexpr uint16_t kEmcyInhibitIndex = 0x1015;
constexpr uint16_t kConsumerIndex = 0x1016;
constexpr uint16_t kProducerIndex = 0x1017;
constexpr uint16_t kSyncOverflowIndex = 0x1019;
constexpr uint16_t kErrorBehaviourIndex = 0x1029;
constexpr uint16_t kSdoServerIndex = 0x1200;

// The signatures 0x1010 and 0x1011 take: ASCII "save" and "load", read as
// a little-endian UNSIGNED32 (CiA 301 §7.5.2.13-14).
constexpr uint32_t kSaveSignature = 0x65766173;
constexpr uint32_t kLoadSignature = 0x64616F6C;

// 0x1029 sub 1 (communication error): what a heartbeat timeout does.
constexpr uint8_t kErrorToPreOperational = 0;  // only from operational
constexpr uint8_t kErrorToStopped = 2;

bool IsRpdoComm(uint16_t index) {
  return index >= kRpdoCommBase && index < kRpdoCommBase + kPdoRange;
}
bool IsTpdoComm(uint16_t index) {
  return index >= kTpdoCommBase && index < kTpdoCommBase + kPdoRange;
}

uint32_t AsUnsigned(const OdEntry& entry, const uint8_t* data) {
  uint32_t value = 0;
  std::memcpy(&value, data, entry.size < 4 ? entry.size : 4);
  return value;
}

// 0x1010/0x1011 sub 1 covers everything, sub 2 the communication and sub 3
// the application parameters; the generator allows no other sub-index.
OdArea StoreArea(uint8_t subindex) {
  if (subindex == 2) return OdArea::kCommunication;
  if (subindex == 3) return OdArea::kApplication;
  return OdArea::kAll;
}

}  // namespace

Node::Node(hal::CanPort& port, const hal::Clock& clock, uint8_t node_id,
           ObjectDictionary& od, NodeListener* listener,
           ParameterPersistence* persistence, uint32_t sdo_timeout_ms)
    : port_(port),
      clock_(clock),
      node_id_(node_id),
      od_(od),
      listener_(listener != nullptr ? *listener : default_listener_),
      parameters_(od, persistence),
      emcy_(od),
      writer_(*this),
      sdo_handler_(od, writer_),
      sdo_(sdo_handler_, sdo_timeout_ms * 1000) {}

void Node::Start() { Reset(ResetKind::kNode); }

void Node::Poll() {
  if (state_ == NmtState::kInitialising) return;  // not started
  const uint64_t now_us = clock_.NowMicros();
  hal::CanFrame frame;
  while (port_.Receive(&frame)) Dispatch(frame, now_us);
  RunTimers(now_us);
}

void Node::RaiseError(uint16_t code, uint8_t register_bits, uint8_t item,
                      uint32_t value) {
  emcy_.Raise(code, register_bits, item, value);
}

void Node::ClearError(uint16_t code) { emcy_.Clear(code); }

void Node::TriggerTpdo(size_t pdo) {
  if (pdo < tpdo_count_) tpdos_[pdo].Trigger();
}

// NMT reset (CiA 301 §7.3.2.2.2): reload the values, restart every
// service, announce boot-up and enter pre-operational autonomously.
void Node::Reset(ResetKind kind) {
  SetState(NmtState::kInitialising);
  sdo_.Reset();
  parameters_.Apply(
      kind == ResetKind::kNode ? OdArea::kAll : OdArea::kCommunication,
      node_id_);
  Configure();
  listener_.OnReset(kind);
  const uint8_t boot_up = 0;
  Send(kHeartbeatBase + node_id_, &boot_up, 1);
  const uint64_t now_us = clock_.NowMicros();
  heartbeat_.Start(od_.Get<uint16_t>(kProducerIndex, 0, 0), now_us);
  SetState(NmtState::kPreOperational);
}

void Node::SetState(NmtState next) {
  if (next == state_) return;
  const NmtState previous = state_;
  if (previous == NmtState::kOperational) {
    for (size_t i = 0; i < rpdo_count_; ++i) rpdos_[i].Stop();
  }
  if (next == NmtState::kStopped) {
    sdo_.Reset();
    emcy_.DropQueued();
  }
  if (next == NmtState::kOperational) {
    const uint64_t now_us = clock_.NowMicros();
    for (size_t i = 0; i < tpdo_count_; ++i) tpdos_[i].Start(now_us);
  }
  state_ = next;
  listener_.OnStateChange(previous, next);
}

void Node::Configure() {
  sync_.Configure(od_.Get<uint32_t>(kSyncCobIdIndex, 0, 0x80),
                  od_.Get<uint8_t>(kSyncOverflowIndex, 0, 0));
  emcy_can_id_ = od_.Get<uint32_t>(kEmcyCobIdIndex, 0, 0x80u + node_id_);
  emcy_.Reset(uint32_t{od_.Get<uint16_t>(kEmcyInhibitIndex, 0, 0)} * 100);
  sdo_rx_can_id_ =
      CanId(od_.Get<uint32_t>(kSdoServerIndex, 1, 0x600u + node_id_));
  sdo_tx_can_id_ =
      CanId(od_.Get<uint32_t>(kSdoServerIndex, 2, 0x580u + node_id_));
  ConfigureHeartbeatConsumer();
  ConfigurePdos();
}

void Node::ConfigurePdos() {
  // RPDOs keep their numbers: up to the highest one the dictionary has,
  // a missing one (cdra has RPDO1 and RPDO4) configures as disabled (its
  // COB-ID reads as invalid).
  rpdo_count_ = 0;
  for (size_t i = 0; i < kMaxPdos; ++i) {
    if (od_.HasObject(static_cast<uint16_t>(kRpdoCommBase + i))) {
      rpdo_count_ = i + 1;
    }
  }
  for (size_t i = 0; i < rpdo_count_; ++i) {
    rpdos_[i].Configure(od_, static_cast<uint16_t>(kRpdoCommBase + i),
                        static_cast<uint16_t>(kRpdoMapBase + i));
  }
  tpdo_count_ = 0;
  while (tpdo_count_ < kMaxPdos &&
         od_.HasObject(static_cast<uint16_t>(kTpdoCommBase + tpdo_count_))) {
    tpdos_[tpdo_count_].Configure(
        od_, static_cast<uint16_t>(kTpdoCommBase + tpdo_count_),
        static_cast<uint16_t>(kTpdoMapBase + tpdo_count_));
    ++tpdo_count_;
  }
}

void Node::ConfigureHeartbeatConsumer() {
  consumer_.Clear();
  const uint8_t n = od_.SubCount(kConsumerIndex);
  for (uint8_t sub = 1; sub <= n; ++sub) {
    consumer_.Configure(sub - 1u, od_.Get<uint32_t>(kConsumerIndex, sub, 0));
  }
  if (lost_count_ > 0) emcy_.Clear(kEmcyHeartbeatLost);
  lost_count_ = 0;
}

void Node::Dispatch(const hal::CanFrame& frame, uint64_t now_us) {
  // 11-bit data frames only: this node serves no remote frames.
  if (frame.extended || frame.rtr) return;
  if (frame.id == kNmtCobId) {
    OnNmt(frame);
    return;
  }
  if (SyncAllowed(state_)) {
    uint8_t counter = 0;
    switch (sync_.OnFrame(frame, &counter)) {
      case SyncConsumer::Result::kSync:
        OnSync(counter, now_us);
        return;
      case SyncConsumer::Result::kBadLength:
        emcy_.Raise(kEmcySyncLength, kEmcySyncLengthRegister, 0, frame.dlc);
        return;
      case SyncConsumer::Result::kNotSync:
        break;
    }
  }
  if (frame.id == sdo_rx_can_id_) {
    uint8_t response[8];
    if (SdoAllowed(state_) &&
        sdo_.OnRequest(frame.data, frame.dlc, now_us, response)) {
      Send(sdo_tx_can_id_, response, 8);
    }
    return;
  }
  if (frame.id > kHeartbeatBase && frame.id <= kHeartbeatBase + 0x7F) {
    OnHeartbeat(frame, now_us);
    return;
  }
  if (PdoAllowed(state_)) OnRpdo(frame, now_us);
}

// Module control (CiA 301 §7.2.8.3.1): 2 bytes, command and node id (0 for
// all nodes). Frames of another length are not NMT commands and ignored.
void Node::OnNmt(const hal::CanFrame& frame) {
  if (frame.dlc != 2) return;
  if (frame.data[1] != 0 && frame.data[1] != node_id_) return;
  switch (static_cast<NmtCommand>(frame.data[0])) {
    case NmtCommand::kStart:
      SetState(NmtState::kOperational);
      break;
    case NmtCommand::kStop:
      SetState(NmtState::kStopped);
      break;
    case NmtCommand::kEnterPreOperational:
      SetState(NmtState::kPreOperational);
      break;
    case NmtCommand::kResetNode:
      Reset(ResetKind::kNode);
      break;
    case NmtCommand::kResetCommunication:
      Reset(ResetKind::kCommunication);
      break;
  }
}

void Node::OnSync(uint8_t counter, uint64_t now_us) {
  emcy_.Clear(kEmcySyncLength);
  listener_.OnSync(counter);
  if (!PdoAllowed(state_)) return;
  for (size_t i = 0; i < tpdo_count_; ++i) {
    if (tpdos_[i].OnSync()) SendTpdo(tpdos_[i], now_us);
  }
  // Highest number first, so that RPDO1, whose controlword and setpoints
  // the application acts on at once, comes last and finds the data the
  // other RPDOs of this SYNC carry (RPDO4's joint rates) already written.
  for (size_t i = rpdo_count_; i-- > 0;) {
    if (rpdos_[i].OnSync()) listener_.OnRpdoWritten(i);
  }
}

bool Node::OnRpdo(const hal::CanFrame& frame, uint64_t now_us) {
  for (size_t i = 0; i < rpdo_count_; ++i) {
    const uint8_t number = static_cast<uint8_t>(i + 1);
    switch (rpdos_[i].OnFrame(frame, now_us)) {
      case Rpdo::Result::kNotMine:
        continue;
      case Rpdo::Result::kTooShort:
        emcy_.Raise(kEmcyPdoLength, kEmcyPdoLengthRegister, number, frame.dlc);
        return true;
      case Rpdo::Result::kTooLong:
        emcy_.Raise(kEmcyPdoLengthExceeded, kEmcyPdoLengthExceededRegister,
                    number, frame.dlc);
        return true;
      case Rpdo::Result::kWritten:
        listener_.OnRpdoWritten(i);
        [[fallthrough]];
      case Rpdo::Result::kBuffered:
        emcy_.Clear(kEmcyPdoLength);
        emcy_.Clear(kEmcyPdoLengthExceeded);
        emcy_.Clear(kEmcyRpdoTimeout);
        return true;
    }
  }
  return false;
}

void Node::OnHeartbeat(const hal::CanFrame& frame, uint64_t now_us) {
  if (frame.dlc != 1) return;  // a heartbeat is one byte, the state
  const uint8_t id = static_cast<uint8_t>(frame.id - kHeartbeatBase);
  if (consumer_.OnHeartbeat(id, now_us) != HeartbeatConsumer::Event::kResumed) {
    return;
  }
  if (--lost_count_ == 0) emcy_.Clear(kEmcyHeartbeatLost);
  listener_.OnHeartbeatResumed(id);
}

void Node::RunTimers(uint64_t now_us) {
  uint8_t response[8];
  if (sdo_.OnTick(now_us, response)) Send(sdo_tx_can_id_, response, 8);
  uint8_t lost = 0;
  while (consumer_.NextTimeout(now_us, &lost)) HeartbeatLost(lost);
  if (PdoAllowed(state_)) {
    for (size_t i = 0; i < rpdo_count_; ++i) {
      if (rpdos_[i].DeadlineMissed(now_us)) {
        emcy_.Raise(kEmcyRpdoTimeout, kEmcyRpdoTimeoutRegister,
                    static_cast<uint8_t>(i + 1), 0);
      }
    }
    for (size_t i = 0; i < tpdo_count_; ++i) {
      if (tpdos_[i].Due(now_us)) SendTpdo(tpdos_[i], now_us);
    }
  }
  if (heartbeat_.Due(now_us)) {
    const uint8_t state = static_cast<uint8_t>(state_);
    Send(kHeartbeatBase + node_id_, &state, 1);
  }
  FlushEmcy(now_us);
}

void Node::FlushEmcy(uint64_t now_us) {
  if (!EmcyAllowed(state_)) return;
  uint8_t data[8];
  while (emcy_.NextFrame(now_us, data)) {
    if (CobIdValid(emcy_can_id_)) Send(CanId(emcy_can_id_), data, 8);
  }
}

// The host is gone: raise the EMCY, tell the application (its drive reacts
// as 0x6007 says), send the EMCY, then take the NMT reaction 0x1029 sub 1
// asks for: the drive's reaction does not depend on the NMT state, and the
// EMCY goes out even where that reaction is stopped.
void Node::HeartbeatLost(uint8_t node_id) {
  ++lost_count_;
  emcy_.Raise(kEmcyHeartbeatLost, kEmcyHeartbeatLostRegister, 0, node_id);
  listener_.OnHeartbeatLost(node_id);
  const uint64_t now_us = clock_.NowMicros();
  FlushEmcy(now_us);
  const uint8_t reaction =
      od_.Get<uint8_t>(kErrorBehaviourIndex, 1, kErrorToPreOperational);
  if (reaction == kErrorToPreOperational && state_ == NmtState::kOperational) {
    SetState(NmtState::kPreOperational);
  } else if (reaction == kErrorToStopped) {
    SetState(NmtState::kStopped);
  }
}

// Every SDO download ends here once its length and limits are checked: the
// node's own rules, then the application's veto, then the command objects
// act or the value is stored and takes effect.
SdoAbort Node::Write(const OdEntry& entry, const uint8_t* data, size_t size) {
  SdoAbort abort = CheckWrite(entry, data);
  if (abort == SdoAbort::kNone) abort = listener_.OnSdoWrite(entry, data, size);
  if (abort != SdoAbort::kNone) return abort;
  switch (entry.index) {
    case kStoreIndex:
      return parameters_.Save(StoreArea(entry.subindex), node_id_)
                 ? SdoAbort::kNone
                 : SdoAbort::kGeneral;
    case kRestoreIndex:
      return parameters_.RestoreDefaults(StoreArea(entry.subindex), node_id_)
                 ? SdoAbort::kNone
                 : SdoAbort::kGeneral;
    case kErrorFieldIndex:  // sub 0; the others are read-only
      emcy_.ClearHistory();
      return SdoAbort::kNone;
    default:
      break;
  }
  od_.Store(entry, data, size);
  AfterWrite(entry);
  listener_.OnObjectWritten(entry);
  return SdoAbort::kNone;
}

SdoAbort Node::CheckWrite(const OdEntry& entry, const uint8_t* data) const {
  const uint32_t value = AsUnsigned(entry, data);
  const uint16_t index = entry.index;
  switch (index) {
    case kStoreIndex:
      return value == kSaveSignature ? SdoAbort::kNone
                                     : SdoAbort::kStoreSignature;
    case kRestoreIndex:
      return value == kLoadSignature ? SdoAbort::kNone
                                     : SdoAbort::kStoreSignature;
    case kErrorFieldIndex:
      return value == 0 ? SdoAbort::kNone : SdoAbort::kInvalidValue;
    case kSyncCobIdIndex:
      // This node consumes SYNC only, on an 11-bit id.
      return (value & (kCobIdSyncGen | kCobIdExtended)) != 0
                 ? SdoAbort::kInvalidValue
                 : SdoAbort::kNone;
    default:
      break;
  }
  if (!IsRpdoComm(index) && !IsTpdoComm(index)) return SdoAbort::kNone;
  // PDO communication parameters (CiA 301 §7.5.2.35-36): the CAN-ID and
  // the inhibit time change only while the PDO is invalid.
  const uint32_t current = od_.Get<uint32_t>(index, kPdoCobIdSub, 0);
  switch (entry.subindex) {
    case kPdoCobIdSub:
      if ((value & kCobIdExtended) != 0) return SdoAbort::kInvalidValue;
      if (!CobIdValid(value)) return SdoAbort::kNone;
      if (IsRestrictedCanId(CanId(value))) return SdoAbort::kInvalidValue;
      return CobIdValid(current) && CanId(value) != CanId(current)
                 ? SdoAbort::kInvalidValue
                 : SdoAbort::kNone;
    case kPdoTypeSub:
      return PdoTypeSupported(static_cast<uint8_t>(value))
                 ? SdoAbort::kNone
                 : SdoAbort::kInvalidValue;
    case kPdoInhibitSub:
      return CobIdValid(current) ? SdoAbort::kInvalidValue : SdoAbort::kNone;
    default:
      return SdoAbort::kNone;
  }
}

void Node::AfterWrite(const OdEntry& entry) {
  const uint16_t index = entry.index;
  switch (index) {
    case kSyncCobIdIndex:
    case kSyncOverflowIndex:
      sync_.Configure(od_.Get<uint32_t>(kSyncCobIdIndex, 0, 0x80),
                      od_.Get<uint8_t>(kSyncOverflowIndex, 0, 0));
      return;
    case kEmcyInhibitIndex:
      emcy_.set_inhibit_us(
          uint32_t{od_.Get<uint16_t>(kEmcyInhibitIndex, 0, 0)} * 100);
      return;
    case kConsumerIndex:
      ConfigureHeartbeatConsumer();
      return;
    case kProducerIndex:
      heartbeat_.Start(od_.Get<uint16_t>(kProducerIndex, 0, 0),
                       clock_.NowMicros());
      return;
    default:
      break;
  }
  if (IsRpdoComm(index)) {
    const size_t n = size_t{index} - kRpdoCommBase;
    if (n >= rpdo_count_) return;
    rpdos_[n].Configure(od_, index, static_cast<uint16_t>(kRpdoMapBase + n));
  } else if (IsTpdoComm(index)) {
    const size_t n = size_t{index} - kTpdoCommBase;
    if (n >= tpdo_count_) return;
    tpdos_[n].Configure(od_, index, static_cast<uint16_t>(kTpdoMapBase + n));
    if (state_ == NmtState::kOperational) tpdos_[n].Start(clock_.NowMicros());
  }
}

void Node::Send(uint32_t can_id, const uint8_t* data, uint8_t dlc) {
  hal::CanFrame frame;
  frame.id = can_id;
  frame.dlc = dlc;
  std::memcpy(frame.data, data, dlc);
  // A full transmit queue drops the frame, as a busy bus would delay it:
  // periodic traffic recovers by itself, and SDO clients retry.
  port_.Send(frame);
}

void Node::SendTpdo(Tpdo& tpdo, uint64_t now_us) {
  hal::CanFrame frame;
  tpdo.Build(now_us, &frame);
  port_.Send(frame);
}

}  // namespace cdra::canopen
