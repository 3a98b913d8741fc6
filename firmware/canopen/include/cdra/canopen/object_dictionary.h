// The object dictionary of one node: the generated table over one storage
// struct of values. Index lookups for the SDO server and the PDOs, and
// typed access for the services; the application uses the generated
// struct's named fields instead.
#ifndef CDRA_CANOPEN_OBJECT_DICTIONARY_H_
#define CDRA_CANOPEN_OBJECT_DICTIONARY_H_

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "cdra/canopen/od_entry.h"
#include "cdra/canopen/sdo_abort.h"

namespace cdra::canopen {

// CANopen is little-endian and values are copied to frames as they lie in
// memory; both targets (Cortex-M4, x86-64) are little-endian.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the object dictionary stores values in CANopen byte order");

// Index ranges of the areas 0x1010/0x1011 store and restore as groups.
enum class OdArea : uint8_t {
  kAll,
  kCommunication,  // 0x1000-0x1FFF
  kApplication,    // 0x2000-0x9FFF: manufacturer and device profile
};
bool InArea(uint16_t index, OdArea area);

class ObjectDictionary {
 public:
  // `storage` is the generated struct the table describes; `image` is
  // scratch space of table.image_size bytes for store and restore.
  ObjectDictionary(const OdTable& table, void* storage, uint8_t* image);
  ObjectDictionary(const ObjectDictionary&) = delete;
  ObjectDictionary& operator=(const ObjectDictionary&) = delete;

  const OdTable& table() const { return table_; }
  const OdEntry* begin() const { return table_.entries; }
  const OdEntry* end() const { return table_.entries + table_.count; }

  // The entry, or null; `abort` (if given) says why: no object or no sub.
  const OdEntry* Find(uint16_t index, uint8_t subindex,
                      SdoAbort* abort = nullptr) const;
  bool HasObject(uint16_t index) const;

  uint8_t* Data(const OdEntry& entry);
  const uint8_t* Data(const OdEntry& entry) const;
  // Bytes an upload sends: the size, or a string's length up to its NUL.
  size_t ValueSize(const OdEntry& entry) const;

  // Checks a download's data against the entry's size (0x06070010 for a
  // numeric object, 0x06070012 past a string's capacity) and limits
  // (0x06090031 above, 0x06090032 below).
  SdoAbort CheckValue(const OdEntry& entry, const uint8_t* data,
                      size_t size) const;
  // Stores raw data (already checked); strings are zero-padded.
  void Store(const OdEntry& entry, const uint8_t* data, size_t size);

  // The entry's default with the node id applied where relative.
  void DefaultValue(const OdEntry& entry, uint8_t node_id, uint8_t* out) const;
  // Sets every entry of the area to its default.
  void LoadDefaults(OdArea area, uint8_t node_id);

  // Typed access by index for the services. Get returns `fallback` when the
  // entry is absent or not of T's size (optional objects); Set returns
  // false then.
  template <typename T>
  T Get(uint16_t index, uint8_t subindex, T fallback) const {
    const OdEntry* e = Find(index, subindex);
    if (e == nullptr || e->size != sizeof(T)) return fallback;
    T value;
    std::memcpy(&value, Data(*e), sizeof(T));
    return value;
  }
  template <typename T>
  bool Set(uint16_t index, uint8_t subindex, T value) {
    const OdEntry* e = Find(index, subindex);
    if (e == nullptr || e->size != sizeof(T)) return false;
    std::memcpy(Data(*e), &value, sizeof(T));
    return true;
  }

  // The number of sub-indices 1..n the object has (its array length).
  uint8_t SubCount(uint16_t index) const;

  uint8_t* image() { return image_; }

 private:
  const OdEntry* LowerBound(uint16_t index, uint8_t subindex) const;

  const OdTable& table_;
  uint8_t* storage_;
  uint8_t* image_;
};

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_OBJECT_DICTIONARY_H_
