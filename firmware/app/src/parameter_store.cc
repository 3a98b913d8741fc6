#include "cdra/app/parameter_store.h"

#include <cstring>

#include "cdra/app/crc32.h"

namespace cdra::app {
namespace {

constexpr size_t kCrcCovered = offsetof(ParameterStore::Header, crc);

// a is newer than b in serial-number arithmetic, so the wrap from 2^32 - 1
// to 0 keeps the order.
bool Newer(uint32_t a, uint32_t b) { return static_cast<int32_t>(a - b) > 0; }

}  // namespace

size_t ParameterStore::Capacity() const {
  const size_t half = storage_.Size() / 2;
  if (half <= sizeof(Header)) return 0;
  const size_t room = half - sizeof(Header);
  return room < kMaxImage ? room : kMaxImage;
}

ParameterStore::Slot ParameterStore::ReadSlot(int slot, void* image) const {
  Slot s{SlotState::kBlank, {}};
  if (!storage_.Read(SlotOffset(slot), &s.header, sizeof(s.header))) {
    s.state = SlotState::kInvalid;
    return s;
  }
  const Header& h = s.header;
  if (h.magic != kMagic) return s;
  s.state = SlotState::kInvalid;
  if (h.format != kFormat || h.size > Capacity()) return s;
  // The CRC runs over the image in chunks, so checking a slot needs no
  // image-sized buffer when the caller only wants the verdict.
  uint32_t crc = Crc32(&h, kCrcCovered);
  uint8_t chunk[64];
  const size_t base = SlotOffset(slot) + sizeof(Header);
  for (size_t at = 0; at < h.size; at += sizeof(chunk)) {
    const size_t n = h.size - at < sizeof(chunk) ? h.size - at : sizeof(chunk);
    if (!storage_.Read(base + at, chunk, n)) return s;
    crc = Crc32(chunk, n, crc);
    if (image != nullptr)
      std::memcpy(static_cast<uint8_t*>(image) + at, chunk, n);
  }
  if (crc == h.crc) s.state = SlotState::kValid;
  return s;
}

int ParameterStore::Newest(uint32_t* sequence, bool* any_written) const {
  int newest = -1;
  *any_written = false;
  for (int slot = 0; slot < 2; ++slot) {
    const Slot s = ReadSlot(slot, nullptr);
    if (s.state != SlotState::kBlank) *any_written = true;
    if (s.state != SlotState::kValid) continue;
    if (newest < 0 || Newer(s.header.sequence, *sequence)) {
      newest = slot;
      *sequence = s.header.sequence;
    }
  }
  return newest;
}

ParameterStore::LoadResult ParameterStore::Load(void* image,
                                                size_t size) const {
  uint32_t sequence = 0;
  bool any_written = false;
  const int newest = Newest(&sequence, &any_written);
  if (newest < 0) {
    return any_written ? LoadResult::kCorrupt : LoadResult::kBlank;
  }
  // Re-read into a scratch buffer and copy out only a complete, valid copy
  // of the size asked for, so a failure leaves `image` untouched.
  uint8_t scratch[kMaxImage];
  const Slot s = ReadSlot(newest, scratch);
  if (s.state != SlotState::kValid || s.header.size != size) {
    return LoadResult::kCorrupt;
  }
  std::memcpy(image, scratch, size);
  return LoadResult::kLoaded;
}

bool ParameterStore::Save(const void* image, size_t size) {
  if (size > Capacity()) return false;
  uint32_t sequence = 0;
  bool any_written = false;
  const int newest = Newest(&sequence, &any_written);
  const int slot = newest == 0 ? 1 : 0;
  Header h{};
  h.magic = kMagic;
  h.format = kFormat;
  h.size = static_cast<uint16_t>(size);
  h.sequence = newest < 0 ? 1u : sequence + 1u;
  h.crc = Crc32(image, size, Crc32(&h, kCrcCovered));
  // The image first, the header last: on storage that writes in order, a
  // torn save then usually leaves a slot without the new header at all.
  // Correctness does not depend on it; the CRC decides.
  const size_t at = SlotOffset(slot);
  return storage_.Write(at + sizeof(Header), image, size) &&
         storage_.Write(at, &h, sizeof(h));
}

uint32_t ParameterStore::NewestSequence() const {
  uint32_t sequence = 0;
  bool any_written = false;
  return Newest(&sequence, &any_written) < 0 ? 0u : sequence;
}

}  // namespace cdra::app
