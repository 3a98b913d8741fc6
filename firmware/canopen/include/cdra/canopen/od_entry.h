// One sub-object of the object dictionary, as the generator
// (protocol/gen_od_cpp.py) emits it from protocol/cdra.eds, and the
// table of all of them.
#ifndef CDRA_CANOPEN_OD_ENTRY_H_
#define CDRA_CANOPEN_OD_ENTRY_H_

#include <cstddef>
#include <cstdint>

#include "cdra/canopen/data_type.h"

namespace cdra::canopen {

// Bits of OdEntry::flags.
enum OdFlag : uint8_t {
  kOdReadable = 1 << 0,        // EDS AccessType ro, rw, rwr, rww or const
  kOdWritable = 1 << 1,        // EDS AccessType wo, rw, rwr or rww
  kOdPdoMappable = 1 << 2,     // EDS PDOMapping=1
  kOdPersist = 1 << 3,         // part of the image 0x1010 stores
  kOdNodeIdRelative = 1 << 4,  // default is "$NODEID+x": node id added
  kOdHasLimits = 1 << 5,       // EDS LowLimit/HighLimit given
};

struct OdEntry {
  uint16_t index;
  uint8_t subindex;
  DataType type;
  uint8_t flags;    // OdFlag bits
  uint16_t size;    // bytes; the capacity for strings
  uint16_t offset;  // of the value in the storage struct; the default value
                    // sits at the same offset in the table's defaults
  // {low, high} in the entry's own type, when kOdHasLimits; else null.
  const void* limits;
};

// The whole dictionary: entries sorted by (index, subindex), the defaults
// (a storage struct holding every default value, node-id-relative ones
// without the node id), and the layout of the persisted parameter image.
struct OdTable {
  const OdEntry* entries;
  size_t count;
  const void* defaults;
  size_t storage_size;
  // Bytes of the image ParameterPersistence saves: a 4-byte layout hash,
  // then the values of every kOdPersist entry in table order.
  size_t image_size;
  // Identifies the persisted layout (indices, types, sizes) so that an
  // image saved by a firmware with another dictionary is not misread.
  uint32_t layout_hash;
};

}  // namespace cdra::canopen

#endif  // CDRA_CANOPEN_OD_ENTRY_H_
