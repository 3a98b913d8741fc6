// A CANopen (CiA 301) slave: NMT, heartbeat producer and consumer, SYNC
// consumer, EMCY producer, SDO server, static RPDOs and TPDOs, store and
// restore of parameters, over one object dictionary and one CAN port.
//
// Single-threaded and allocation-free: the application calls Start() once,
// then Poll() often (every control cycle); Poll drains the received frames
// and runs the timers, calling the NodeListener from inside.
#ifndef CDRA_CANOPEN_NODE_H_
#define CDRA_CANOPEN_NODE_H_

#include <cstddef>
#include <cstdint>

#include "cdra/canopen/emcy_producer.h"
#include "cdra/canopen/heartbeat_consumer.h"
#include "cdra/canopen/heartbeat_producer.h"
#include "cdra/canopen/nmt.h"
#include "cdra/canopen/node_listener.h"
#include "cdra/canopen/object_dictionary.h"
#include "cdra/canopen/od_transfer_handler.h"
#include "cdra/canopen/parameter_image.h"
#include "cdra/canopen/parameter_persistence.h"
#include "cdra/canopen/rpdo.h"
#include "cdra/canopen/sdo_server.h"
#include "cdra/canopen/sync_consumer.h"
#include "cdra/canopen/tpdo.h"
#include "cdra/hal/hal.h"

namespace cdra::canopen {

class Node {
 public:
  static constexpr size_t kMaxPdos = 8;                   // per direction
  static constexpr uint32_t kDefaultSdoTimeoutMs = 1000;  // bus.yaml

  // `node_id` is 1..127. `listener` and `persistence` may be null (no
  // hooks; store and restore then fail with 0x08000000). All references
  // must outlive the node.
  Node(hal::CanPort& port, const hal::Clock& clock, uint8_t node_id,
       ObjectDictionary& od, NodeListener* listener = nullptr,
       ParameterPersistence* persistence = nullptr,
       uint32_t sdo_timeout_ms = kDefaultSdoTimeoutMs);
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // Power-on: loads the saved values (or defaults), sends the boot-up
  // message and enters pre-operational.
  void Start();
  // Handles every received frame, then the timers.
  void Poll();

  NmtState state() const { return state_; }
  uint8_t node_id() const { return node_id_; }
  ObjectDictionary& od() { return od_; }

  // Application errors (codes and bits: protocol/errors.yaml). Raising an
  // active code again does nothing; clearing the last one sends the error
  // reset EMCY.
  void RaiseError(uint16_t code, uint8_t register_bits, uint8_t item = 0,
                  uint32_t value = 0);
  void ClearError(uint16_t code);
  bool ErrorActive(uint16_t code) const { return emcy_.Active(code); }
  uint8_t error_register() const { return emcy_.error_register(); }

  // An application event for TPDO `pdo` (0-based): an event-driven TPDO is
  // sent (after its inhibit time), an acyclic synchronous one at the next
  // SYNC.
  void TriggerTpdo(size_t pdo);
  // Re-reads every PDO's parameters from the dictionary (after the
  // application filled some at reset, e.g. the peer RPDOs' COB-IDs).
  void ConfigurePdos();

 private:
  // The node's rules for downloads (see Write in node.cc).
  class Writer : public ObjectWriter {
   public:
    explicit Writer(Node& node) : node_(node) {}
    SdoAbort Write(const OdEntry& entry, const uint8_t* data,
                   size_t size) override {
      return node_.Write(entry, data, size);
    }

   private:
    Node& node_;
  };

  void Reset(ResetKind kind);
  void SetState(NmtState next);
  void Configure();
  void ConfigureHeartbeatConsumer();

  void Dispatch(const hal::CanFrame& frame, uint64_t now_us);
  void OnNmt(const hal::CanFrame& frame);
  void OnSync(uint8_t counter, uint64_t now_us);
  bool OnRpdo(const hal::CanFrame& frame, uint64_t now_us);
  void OnHeartbeat(const hal::CanFrame& frame, uint64_t now_us);
  void RunTimers(uint64_t now_us);
  void FlushEmcy(uint64_t now_us);
  void HeartbeatLost(uint8_t node_id);

  SdoAbort Write(const OdEntry& entry, const uint8_t* data, size_t size);
  SdoAbort CheckWrite(const OdEntry& entry, const uint8_t* data) const;
  void AfterWrite(const OdEntry& entry);

  void Send(uint32_t can_id, const uint8_t* data, uint8_t dlc);
  void SendTpdo(Tpdo& tpdo, uint64_t now_us);

  hal::CanPort& port_;
  const hal::Clock& clock_;
  const uint8_t node_id_;
  ObjectDictionary& od_;
  NodeListener default_listener_;
  NodeListener& listener_;
  ParameterImage parameters_;

  NmtState state_ = NmtState::kInitialising;
  EmcyProducer emcy_;
  HeartbeatProducer heartbeat_;
  HeartbeatConsumer consumer_;
  SyncConsumer sync_;
  Writer writer_;
  OdTransferHandler sdo_handler_;
  SdoServer sdo_;
  Rpdo rpdos_[kMaxPdos];
  Tpdo tpdos_[kMaxPdos];
  size_t rpdo_count_ = 0;
  size_t tpdo_count_ = 0;
  uint32_t emcy_can_id_ = 0;
  uint32_t sdo_rx_can_id_ = 0;
  uint32_t sdo_tx_can_id_ = 0;
  size_t lost_count_ = 0;  // monitored nodes whose heartbeat timed out
};

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_NODE_H_
