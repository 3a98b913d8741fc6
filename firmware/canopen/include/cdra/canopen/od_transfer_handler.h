// SDO transfers to and from object dictionary entries. Length errors
// (protocol/errors.yaml): a numeric object's size differing, indicated or
// transferred, is 0x06070010; a string longer than its capacity or than the
// indicated size is 0x06070012, shorter than the indicated size 0x06070013.
// A download is
// buffered whole and committed only once complete and valid, so a failed or
// aborted transfer never leaves half a value; an upload is a snapshot taken
// at initiation, so a segmented read is consistent.
#ifndef CDRA_CANOPEN_OD_TRANSFER_HANDLER_H_
#define CDRA_CANOPEN_OD_TRANSFER_HANDLER_H_

#include <cstddef>
#include <cstdint>

#include "cdra/canopen/object_dictionary.h"
#include "cdra/canopen/sdo_transfer_handler.h"

namespace cdra::canopen {

// Applies a checked download (access, length and limits already verified);
// the node implements it for objects with side effects (store, PDO
// parameters, heartbeat times) and the application's veto.
class ObjectWriter {
 public:
  virtual ~ObjectWriter() = default;
  virtual SdoAbort Write(const OdEntry& entry, const uint8_t* data,
                         size_t size) = 0;
};

class OdTransferHandler : public SdoTransferHandler {
 public:
  // The largest value an SDO transfer carries; the generator checks every
  // entry fits.
  static constexpr size_t kMaxValueSize = 256;

  OdTransferHandler(ObjectDictionary& od, ObjectWriter& writer)
      : od_(od), writer_(writer) {}

  SdoAbort BeginDownload(uint16_t index, uint8_t subindex, DownloadSize kind,
                         size_t size) override;
  SdoAbort WriteData(const uint8_t* data, size_t size) override;
  SdoAbort EndDownload() override;
  SdoAbort BeginUpload(uint16_t index, uint8_t subindex, size_t* size) override;
  size_t ReadData(uint8_t* data, size_t max) override;
  void Cancel() override;

 private:
  SdoAbort TooLong() const;

  ObjectDictionary& od_;
  ObjectWriter& writer_;
  const OdEntry* entry_ = nullptr;
  DownloadSize kind_ = DownloadSize::kIndicated;
  uint8_t buffer_[kMaxValueSize] = {};
  size_t indicated_ = 0;
  size_t size_ = 0;  // bytes in buffer_
  size_t read_ = 0;  // bytes of buffer_ already uploaded
};

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_OD_TRANSFER_HANDLER_H_
