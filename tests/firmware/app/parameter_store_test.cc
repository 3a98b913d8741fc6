#include "cdra/app/parameter_store.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "cdra/app/crc32.h"
#include "fake_hal.h"

namespace cdra::app {
namespace {

using testing::FakeStorage;
using Bytes = std::vector<uint8_t>;
using Result = ParameterStore::LoadResult;

constexpr size_t kStorage = 1024;
constexpr size_t kImage = 300;  // the size of a CANopen image, roughly

Bytes Image(uint8_t seed, size_t size = kImage) {
  Bytes b(size);
  for (size_t i = 0; i < size; ++i) {
    b[i] = static_cast<uint8_t>(seed * 31 + i * 7 + (i >> 3));
  }
  return b;
}

Result LoadInto(hal::Storage& storage, Bytes* out, size_t size = kImage) {
  ParameterStore store(storage);  // a fresh object: as after a reset
  out->assign(size, 0xAA);
  return store.Load(out->data(), size);
}

ParameterStore::Header HeaderAt(const FakeStorage& s, size_t offset) {
  ParameterStore::Header h;
  std::memcpy(&h, s.bytes.data() + offset, sizeof(h));
  return h;
}

TEST(ParameterStore, BlankStorageHoldsNothing) {
  for (uint8_t fill : {uint8_t{0xFF}, uint8_t{0x00}}) {
    FakeStorage storage(kStorage, fill);
    Bytes out;
    EXPECT_EQ(LoadInto(storage, &out), Result::kBlank);
    EXPECT_EQ(out, Bytes(kImage, 0xAA)) << "untouched on failure";
    EXPECT_EQ(ParameterStore(storage).NewestSequence(), 0u);
  }
}

TEST(ParameterStore, SavesAlternateBetweenSlotsWithRisingSequence) {
  FakeStorage storage(kStorage);
  ParameterStore store(storage);
  EXPECT_EQ(store.Capacity(), kStorage / 2 - sizeof(ParameterStore::Header));
  for (uint8_t k = 1; k <= 5; ++k) {
    ASSERT_TRUE(store.Save(Image(k).data(), kImage));
    EXPECT_EQ(store.NewestSequence(), k);
    const int slot = (k - 1) % 2;  // first save goes to slot 0
    const auto h = HeaderAt(storage, store.SlotOffset(slot));
    EXPECT_EQ(h.magic, ParameterStore::kMagic);
    EXPECT_EQ(h.sequence, k);
    EXPECT_EQ(h.size, kImage);
    Bytes out;
    ASSERT_EQ(LoadInto(storage, &out), Result::kLoaded);
    EXPECT_EQ(out, Image(k));
  }
}

TEST(ParameterStore, RefusesImagesThatDoNotFitAndKeepsThePrevious) {
  FakeStorage storage(kStorage);
  ParameterStore store(storage);
  ASSERT_TRUE(store.Save(Image(1).data(), kImage));
  const Bytes big = Image(2, store.Capacity() + 1);
  EXPECT_FALSE(store.Save(big.data(), big.size()));
  Bytes out;
  ASSERT_EQ(LoadInto(storage, &out), Result::kLoaded);
  EXPECT_EQ(out, Image(1));
  FakeStorage tiny(2 * sizeof(ParameterStore::Header));
  EXPECT_EQ(ParameterStore(tiny).Capacity(), 0u);
  EXPECT_FALSE(ParameterStore(tiny).Save(Image(1).data(), 1));
}

TEST(ParameterStore, AnImageOfAnotherSizeIsNotLoaded) {
  FakeStorage storage(kStorage);
  ParameterStore store(storage);
  ASSERT_TRUE(store.Save(Image(1).data(), kImage));
  Bytes out;
  EXPECT_EQ(LoadInto(storage, &out, kImage - 4), Result::kCorrupt);
  EXPECT_EQ(out, Bytes(kImage - 4, 0xAA));
}

TEST(ParameterStore, ACorruptedNewestCopyFallsBackToThePrevious) {
  FakeStorage storage(kStorage);
  ParameterStore store(storage);
  ASSERT_TRUE(store.Save(Image(1).data(), kImage));  // slot 0
  ASSERT_TRUE(store.Save(Image(2).data(), kImage));  // slot 1, newest
  const size_t image1 = store.SlotOffset(1) + sizeof(ParameterStore::Header);
  for (size_t i = 0; i < kImage; i += 37) {
    FakeStorage damaged = storage;
    damaged.bytes[image1 + i] ^= 0x10;
    Bytes out;
    ASSERT_EQ(LoadInto(damaged, &out), Result::kLoaded) << i;
    EXPECT_EQ(out, Image(1)) << i;
  }
  // Both damaged: corrupt, not blank (EMCY 0x5530 is due).
  FakeStorage both = storage;
  both.bytes[sizeof(ParameterStore::Header) + 5] ^= 1;
  both.bytes[image1 + 5] ^= 1;
  Bytes out;
  EXPECT_EQ(LoadInto(both, &out), Result::kCorrupt);
}

TEST(ParameterStore, SequenceNumbersCompareAcrossTheWrap) {
  FakeStorage storage(kStorage);
  ParameterStore store(storage);
  ASSERT_TRUE(store.Save(Image(1).data(), kImage));  // slot 0
  ASSERT_TRUE(store.Save(Image(2).data(), kImage));  // slot 1
  // Rewrite the sequences as 0xFFFFFFFF (slot 0) and 0 (slot 1): after
  // 2^32 saves, 0 is the newer.
  const uint32_t seqs[2] = {0xFFFFFFFFu, 0u};
  for (int slot = 0; slot < 2; ++slot) {
    const size_t at = store.SlotOffset(slot);
    auto h = HeaderAt(storage, at);
    h.sequence = seqs[slot];
    h.crc = Crc32(storage.bytes.data() + at + sizeof(h), kImage,
                  Crc32(&h, offsetof(ParameterStore::Header, crc)));
    std::memcpy(storage.bytes.data() + at, &h, sizeof(h));
  }
  Bytes out;
  ASSERT_EQ(LoadInto(storage, &out), Result::kLoaded);
  EXPECT_EQ(out, Image(2));
  EXPECT_EQ(store.NewestSequence(), 0u);
  // The next save overwrites slot 0 (the older) with sequence 1.
  ASSERT_TRUE(store.Save(Image(3).data(), kImage));
  EXPECT_EQ(HeaderAt(storage, store.SlotOffset(0)).sequence, 1u);
  ASSERT_EQ(LoadInto(storage, &out), Result::kLoaded);
  EXPECT_EQ(out, Image(3));
}

// The acceptance test of issue 3: a reset at every byte of a save (both
// writes: image, then header) leaves the previous values or the new ones,
// never garbage and never nothing. Run for storage that keeps stale bytes
// and for flash that erases before programming, with one and with two
// earlier saves (so the slot written over held nothing, or an older copy).
TEST(ParameterStore, ATornSaveAtEveryByteLoadsThePreviousOrTheNewValues) {
  const size_t total = sizeof(ParameterStore::Header) + kImage;
  for (bool flash : {false, true}) {
    for (int history = 1; history <= 2; ++history) {
      FakeStorage before(kStorage);
      before.erase_first = flash;
      {
        ParameterStore store(before);
        for (int k = 1; k <= history; ++k) {
          ASSERT_TRUE(
              store.Save(Image(static_cast<uint8_t>(k)).data(), kImage));
        }
      }
      const Bytes previous = Image(static_cast<uint8_t>(history));
      const Bytes next = Image(99);
      int loaded_new = 0;
      for (size_t k = 0; k <= total; ++k) {
        FakeStorage storage = before;
        storage.budget = static_cast<long>(k);
        ParameterStore(storage).Save(next.data(), kImage);
        storage.budget = -1;  // power is back
        Bytes out;
        ASSERT_EQ(LoadInto(storage, &out), Result::kLoaded)
            << "flash " << flash << " history " << history << " byte " << k;
        const bool is_previous = out == previous;
        const bool is_next = out == next;
        ASSERT_TRUE(is_previous || is_next)
            << "garbage at flash " << flash << " history " << history
            << " byte " << k;
        loaded_new += is_next;
        if (k == total) {
          EXPECT_TRUE(is_next);
        }
        // And the store still works: the next save after the reset lands.
        ParameterStore store(storage);
        ASSERT_TRUE(store.Save(Image(7).data(), kImage));
        ASSERT_EQ(LoadInto(storage, &out), Result::kLoaded);
        EXPECT_EQ(out, Image(7));
      }
      // The new values appear only once the header is complete.
      EXPECT_EQ(loaded_new, 1) << "flash " << flash << " history " << history;
    }
  }
}

}  // namespace
}  // namespace cdra::app
