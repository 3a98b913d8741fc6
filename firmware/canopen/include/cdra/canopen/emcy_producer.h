// The EMCY producer (CiA 301 §7.2.7): the error register 0x1001, the
// pre-defined error field 0x1003 (newest first) and the emergency frames,
// spaced by the inhibit time 0x1015. An error is raised once while active;
// clearing the last active error sends the "error reset" EMCY (code 0).
// Frame layout (protocol/errors.yaml): code (2 bytes), 0x1001, an item
// byte (the cable, joint or PDO the code names) and a 32-bit value.
#ifndef CDRA_CANOPEN_EMCY_PRODUCER_H_
#define CDRA_CANOPEN_EMCY_PRODUCER_H_

#include <cstddef>
#include <cstdint>

#include "cdra/canopen/generated/cdra_errors.h"
#include "cdra/canopen/object_dictionary.h"

namespace cdra::canopen {

// The error-register bits and the EMCY codes are generated from
// protocol/errors.yaml (cdra_errors.h).

class EmcyProducer {
 public:
  static constexpr size_t kMaxActive = 8;
  static constexpr size_t kQueueSize = 8;

  explicit EmcyProducer(ObjectDictionary& od) : od_(od) {}

  // Forgets every error, the history and queued frames (reset comm).
  void Reset(uint32_t inhibit_us);
  // Makes `code` active with its error register bits: records it in 0x1003
  // and queues its frame. A code already active is not raised again.
  void Raise(uint16_t code, uint8_t register_bits, uint8_t item,
             uint32_t value);
  // Ends `code`; when none remains, queues the error-reset frame.
  void Clear(uint16_t code);
  bool Active(uint16_t code) const;
  // 0x1003 sub 0 written with 0 (the only value CiA 301 allows).
  void ClearHistory();
  // 0x1015 written.
  void set_inhibit_us(uint32_t inhibit_us) { inhibit_us_ = inhibit_us; }
  // Drops queued frames (on entering stopped, where EMCY is not sent).
  void DropQueued() { queued_ = 0; }

  // The next frame's 8 data bytes, once the inhibit time since the last one
  // has passed.
  bool NextFrame(uint64_t now_us, uint8_t data[8]);
  uint8_t error_register() const { return error_register_; }

 private:
  struct Error {
    uint16_t code;
    uint8_t bits;
  };
  void UpdateRegister();
  void Queue(uint16_t code, uint8_t item, uint32_t value);
  void Record(uint16_t code);

  ObjectDictionary& od_;
  Error active_[kMaxActive] = {};
  size_t active_count_ = 0;
  uint8_t error_register_ = 0;
  uint8_t queue_[kQueueSize][8] = {};
  size_t head_ = 0;
  size_t queued_ = 0;
  uint32_t inhibit_us_ = 0;
  uint64_t last_sent_us_ = 0;
  bool sent_any_ = false;
};

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_EMCY_PRODUCER_H_
