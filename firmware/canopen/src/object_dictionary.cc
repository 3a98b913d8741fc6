#include "cdra/canopen/object_dictionary.h"

namespace cdra::canopen {
namespace {

bool Before(const OdEntry& e, uint16_t index, uint8_t subindex) {
  return e.index < index || (e.index == index && e.subindex < subindex);
}

template <typename T>
SdoAbort CheckLimits(const void* limits, const uint8_t* data) {
  T value;
  T bounds[2];
  std::memcpy(&value, data, sizeof(T));
  std::memcpy(bounds, limits, sizeof(bounds));
  if (value < bounds[0]) return SdoAbort::kValueTooLow;
  if (bounds[1] < value) return SdoAbort::kValueTooHigh;
  // A NaN passes neither comparison; it is no valid parameter either.
  if (!(value == value)) return SdoAbort::kInvalidValue;
  return SdoAbort::kNone;
}

SdoAbort CheckLimits(const OdEntry& e, const uint8_t* data) {
  switch (e.type) {
    case DataType::kInteger8:
      return CheckLimits<int8_t>(e.limits, data);
    case DataType::kInteger16:
      return CheckLimits<int16_t>(e.limits, data);
    case DataType::kInteger32:
      return CheckLimits<int32_t>(e.limits, data);
    case DataType::kInteger64:
      return CheckLimits<int64_t>(e.limits, data);
    case DataType::kBoolean:
    case DataType::kUnsigned8:
      return CheckLimits<uint8_t>(e.limits, data);
    case DataType::kUnsigned16:
      return CheckLimits<uint16_t>(e.limits, data);
    case DataType::kUnsigned32:
      return CheckLimits<uint32_t>(e.limits, data);
    case DataType::kUnsigned64:
      return CheckLimits<uint64_t>(e.limits, data);
    case DataType::kReal32:
      return CheckLimits<float>(e.limits, data);
    case DataType::kReal64:
      return CheckLimits<double>(e.limits, data);
    case DataType::kVisibleString:
    case DataType::kOctetString:
      return SdoAbort::kNone;
  }
  return SdoAbort::kNone;
}

}  // namespace

bool InArea(uint16_t index, OdArea area) {
  switch (area) {
    case OdArea::kAll:
      return true;
    case OdArea::kCommunication:
      return index >= 0x1000 && index <= 0x1FFF;
    case OdArea::kApplication:
      return index >= 0x2000 && index <= 0x9FFF;
  }
  return false;
}

ObjectDictionary::ObjectDictionary(const OdTable& table, void* storage,
                                   uint8_t* image)
    : table_(table), storage_(static_cast<uint8_t*>(storage)), image_(image) {}

const OdEntry* ObjectDictionary::LowerBound(uint16_t index,
                                            uint8_t subindex) const {
  // The first entry not before (index, subindex).
  const OdEntry* lo = begin();
  size_t n = table_.count;
  while (n > 0) {
    const size_t half = n / 2;
    if (Before(lo[half], index, subindex)) {
      lo += half + 1;
      n -= half + 1;
    } else {
      n = half;
    }
  }
  return lo;
}

const OdEntry* ObjectDictionary::Find(uint16_t index, uint8_t subindex,
                                      SdoAbort* abort) const {
  const OdEntry* e = LowerBound(index, subindex);
  if (e != end() && e->index == index && e->subindex == subindex) return e;
  if (abort != nullptr) {
    *abort = HasObject(index) ? SdoAbort::kNoSubindex : SdoAbort::kNoObject;
  }
  return nullptr;
}

bool ObjectDictionary::HasObject(uint16_t index) const {
  const OdEntry* e = LowerBound(index, 0);
  return e != end() && e->index == index;
}

uint8_t* ObjectDictionary::Data(const OdEntry& entry) {
  return storage_ + entry.offset;
}

const uint8_t* ObjectDictionary::Data(const OdEntry& entry) const {
  return storage_ + entry.offset;
}

size_t ObjectDictionary::ValueSize(const OdEntry& entry) const {
  if (!IsString(entry.type) || entry.type == DataType::kOctetString) {
    return entry.size;
  }
  const void* nul = std::memchr(Data(entry), 0, entry.size);
  return nul == nullptr ? entry.size
                        : static_cast<size_t>(static_cast<const uint8_t*>(nul) -
                                              Data(entry));
}

SdoAbort ObjectDictionary::CheckValue(const OdEntry& entry, const uint8_t* data,
                                      size_t size) const {
  if (IsString(entry.type)) {
    if (size > entry.size) return SdoAbort::kLengthTooHigh;
  } else if (size != entry.size) {
    return SdoAbort::kLengthMismatch;
  }
  if ((entry.flags & kOdHasLimits) == 0) return SdoAbort::kNone;
  return CheckLimits(entry, data);
}

void ObjectDictionary::Store(const OdEntry& entry, const uint8_t* data,
                             size_t size) {
  uint8_t* dst = Data(entry);
  std::memcpy(dst, data, size);
  std::memset(dst + size, 0, entry.size - size);
}

void ObjectDictionary::DefaultValue(const OdEntry& entry, uint8_t node_id,
                                    uint8_t* out) const {
  std::memcpy(out, static_cast<const uint8_t*>(table_.defaults) + entry.offset,
              entry.size);
  if ((entry.flags & kOdNodeIdRelative) == 0) return;
  // Relative defaults are unsigned integers (COB-IDs): add the node id.
  uint64_t value = 0;
  std::memcpy(&value, out, entry.size);
  value += node_id;
  std::memcpy(out, &value, entry.size);
}

void ObjectDictionary::LoadDefaults(OdArea area, uint8_t node_id) {
  for (const OdEntry& e : *this) {
    if (InArea(e.index, area)) DefaultValue(e, node_id, Data(e));
  }
}

uint8_t ObjectDictionary::SubCount(uint16_t index) const {
  uint8_t count = 0;
  for (const OdEntry* e = LowerBound(index, 1); e != end() && e->index == index;
       ++e) {
    ++count;
  }
  return count;
}

}  // namespace cdra::canopen
