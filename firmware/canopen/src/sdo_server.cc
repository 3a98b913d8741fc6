#include "cdra/canopen/sdo_server.h"

#include <cstring>

namespace cdra::canopen {
namespace {

// Command specifiers (bits 7-5 of byte 0), CiA 301 §7.2.4.3.
constexpr uint8_t kCcsDownloadSegment = 0;
constexpr uint8_t kCcsInitiateDownload = 1;
constexpr uint8_t kCcsInitiateUpload = 2;
constexpr uint8_t kCcsUploadSegment = 3;
constexpr uint8_t kCcsAbort = 4;

constexpr uint8_t kScsUploadSegment = 0x00;
constexpr uint8_t kScsDownloadSegment = 0x20;
constexpr uint8_t kScsInitiateUpload = 0x40;
constexpr uint8_t kScsInitiateDownload = 0x60;
constexpr uint8_t kScsAbort = 0x80;

constexpr uint8_t kToggle = 0x10;
constexpr uint8_t kExpedited = 0x02;
constexpr uint8_t kSizeIndicated = 0x01;
constexpr uint8_t kLastSegment = 0x01;
constexpr size_t kSegmentData = 7;

uint32_t ReadU32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 |
         uint32_t{p[3]} << 24;
}

void WriteU32(uint32_t v, uint8_t* p) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

void Header(uint8_t command, uint16_t index, uint8_t subindex,
            uint8_t response[8]) {
  std::memset(response, 0, 8);
  response[0] = command;
  response[1] = static_cast<uint8_t>(index);
  response[2] = static_cast<uint8_t>(index >> 8);
  response[3] = subindex;
}

}  // namespace

void SdoServer::Reset() {
  if (state_ != State::kIdle) handler_.Cancel();
  state_ = State::kIdle;
}

bool SdoServer::OnRequest(const uint8_t* data, uint8_t dlc, uint64_t now_us,
                          uint8_t response[8]) {
  last_us_ = now_us;
  const uint8_t ccs = dlc > 0 ? static_cast<uint8_t>(data[0] >> 5) : 0xFF;
  if (ccs == kCcsAbort) {
    Reset();
    return false;
  }
  if (dlc != 8) {
    if (state_ == State::kIdle) {
      // The multiplexer from the bytes present, zero where absent.
      uint8_t mux[4] = {};
      std::memcpy(mux, data, dlc < 4 ? dlc : 4);
      index_ = static_cast<uint16_t>(mux[1] | mux[2] << 8);
      subindex_ = mux[3];
    }
    return Abort(SdoAbort::kCommandSpecifier, response);
  }
  switch (state_) {
    case State::kIdle:
      if (ccs == kCcsInitiateDownload) return InitiateDownload(data, response);
      if (ccs == kCcsInitiateUpload) return InitiateUpload(data, response);
      break;
    case State::kDownloading:
      if (ccs == kCcsDownloadSegment) return DownloadSegment(data, response);
      break;
    case State::kUploading:
      if (ccs == kCcsUploadSegment) return UploadSegment(data, response);
      break;
  }
  if (state_ == State::kIdle) {
    index_ = static_cast<uint16_t>(data[1] | data[2] << 8);
    subindex_ = data[3];
  }
  return Abort(SdoAbort::kCommandSpecifier, response);
}

bool SdoServer::OnTick(uint64_t now_us, uint8_t response[8]) {
  if (state_ == State::kIdle || now_us - last_us_ < timeout_us_) return false;
  return Abort(SdoAbort::kTimeout, response);
}

bool SdoServer::InitiateDownload(const uint8_t* data, uint8_t response[8]) {
  index_ = static_cast<uint16_t>(data[1] | data[2] << 8);
  subindex_ = data[3];
  const bool expedited = (data[0] & kExpedited) != 0;
  const bool indicated = (data[0] & kSizeIndicated) != 0;
  SdoAbort abort = SdoAbort::kNone;
  if (expedited) {
    const size_t n = indicated ? 4 - ((data[0] >> 2) & 0x3) : 4;
    abort = handler_.BeginDownload(
        index_, subindex_,
        indicated ? DownloadSize::kIndicated : DownloadSize::kPadded, n);
    if (abort == SdoAbort::kNone) abort = handler_.WriteData(data + 4, n);
    if (abort == SdoAbort::kNone) abort = handler_.EndDownload();
  } else {
    abort = handler_.BeginDownload(
        index_, subindex_,
        indicated ? DownloadSize::kIndicated : DownloadSize::kUnindicated,
        indicated ? ReadU32(data + 4) : 0);
    if (abort == SdoAbort::kNone) {
      state_ = State::kDownloading;
      toggle_ = 0;
    }
  }
  if (abort != SdoAbort::kNone) return Abort(abort, response);
  Header(kScsInitiateDownload, index_, subindex_, response);
  return true;
}

bool SdoServer::DownloadSegment(const uint8_t* data, uint8_t response[8]) {
  if ((data[0] & kToggle) != toggle_) {
    return Abort(SdoAbort::kToggleBit, response);
  }
  const size_t n = kSegmentData - ((data[0] >> 1) & 0x7);
  SdoAbort abort = handler_.WriteData(data + 1, n);
  if (abort == SdoAbort::kNone && (data[0] & kLastSegment) != 0) {
    state_ = State::kIdle;
    abort = handler_.EndDownload();
  }
  if (abort != SdoAbort::kNone) return Abort(abort, response);
  std::memset(response, 0, 8);
  response[0] = static_cast<uint8_t>(kScsDownloadSegment | toggle_);
  toggle_ ^= kToggle;
  return true;
}

bool SdoServer::InitiateUpload(const uint8_t* data, uint8_t response[8]) {
  index_ = static_cast<uint16_t>(data[1] | data[2] << 8);
  subindex_ = data[3];
  size_t size = 0;
  const SdoAbort abort = handler_.BeginUpload(index_, subindex_, &size);
  if (abort != SdoAbort::kNone) return Abort(abort, response);
  if (size >= 1 && size <= 4) {
    Header(static_cast<uint8_t>(kScsInitiateUpload | (4 - size) << 2 |
                                kExpedited | kSizeIndicated),
           index_, subindex_, response);
    handler_.ReadData(response + 4, size);
    return true;
  }
  // Segmented, also for an empty value (an expedited upload carries 1-4).
  Header(kScsInitiateUpload | kSizeIndicated, index_, subindex_, response);
  WriteU32(static_cast<uint32_t>(size), response + 4);
  state_ = State::kUploading;
  size_ = size;
  transferred_ = 0;
  toggle_ = 0;
  return true;
}

bool SdoServer::UploadSegment(const uint8_t* data, uint8_t response[8]) {
  if ((data[0] & kToggle) != toggle_) {
    return Abort(SdoAbort::kToggleBit, response);
  }
  std::memset(response, 0, 8);
  const size_t n = handler_.ReadData(response + 1, kSegmentData);
  transferred_ += n;
  const bool last = transferred_ >= size_;
  response[0] =
      static_cast<uint8_t>(kScsUploadSegment | toggle_ |
                           (kSegmentData - n) << 1 | (last ? kLastSegment : 0));
  toggle_ ^= kToggle;
  if (last) state_ = State::kIdle;
  return true;
}

bool SdoServer::Abort(SdoAbort code, uint8_t response[8]) {
  Reset();
  Header(kScsAbort, index_, subindex_, response);
  WriteU32(static_cast<uint32_t>(code), response + 4);
  return true;
}

}  // namespace cdra::canopen
