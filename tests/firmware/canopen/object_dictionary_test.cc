// The generated dictionary and ObjectDictionary: lookups, the generated
// named fields against index access, sizes, limits and defaults.
#include "cdra/canopen/object_dictionary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "cdra/canopen/generated/cdra_od.h"
#include "cdra/canopen/generated/test_od.h"

namespace cdra::canopen {
namespace {

TEST(ObjectDictionary, TableIsSortedAndOffsetsFitStorage) {
  for (const OdTable* t : {&od::kTable, &test_od::kTable}) {
    for (size_t i = 0; i < t->count; ++i) {
      const OdEntry& e = t->entries[i];
      EXPECT_LE(e.offset + e.size, t->storage_size);
      if (i == 0) continue;
      const OdEntry& p = t->entries[i - 1];
      EXPECT_TRUE(p.index < e.index ||
                  (p.index == e.index && p.subindex < e.subindex))
          << std::hex << e.index << " sub " << int{e.subindex};
    }
  }
}

TEST(ObjectDictionary, FindsEntriesAndSaysWhyNot) {
  od::Dictionary d;
  SdoAbort why = SdoAbort::kNone;
  const OdEntry* e = d.od().Find(0x2200, 3, &why);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->type, DataType::kUnsigned16);
  EXPECT_EQ(d.od().Find(0x2200, 7, &why), nullptr);
  EXPECT_EQ(why, SdoAbort::kNoSubindex);
  EXPECT_EQ(d.od().Find(0x2F00, 0, &why), nullptr);
  EXPECT_EQ(why, SdoAbort::kNoObject);
  EXPECT_TRUE(d.od().HasObject(0x1018));
  EXPECT_FALSE(d.od().HasObject(0x1019));
  EXPECT_EQ(d.od().SubCount(0x2200), 6);
  EXPECT_EQ(d.od().SubCount(0x1003), 8);
}

TEST(ObjectDictionary, NamedFieldsAreTheIndexedValues) {
  od::Dictionary d;
  d.values().cable_length[2] = 16725;  // 0x2200 sub 3
  EXPECT_EQ(d.od().Get<uint16_t>(0x2200, 3, 0), 16725);
  ASSERT_TRUE(d.od().Set<float>(0x2050, 1, 7.5f));  // Position Kp
  EXPECT_EQ(d.values().loop_gains.position_kp, 7.5f);
  ASSERT_TRUE(d.od().Set<uint16_t>(0x6040, 0, 0x000F));
  EXPECT_EQ(d.values().controlword, 0x000F);
  // The wrong size or a missing entry gives the fallback.
  EXPECT_EQ(d.od().Get<uint32_t>(0x2200, 3, 99u), 99u);
  EXPECT_EQ(d.od().Get<uint8_t>(0x2F00, 0, 7), 7);
}

TEST(ObjectDictionary, DefaultsComeFromTheEds) {
  od::Dictionary d;
  EXPECT_EQ(d.values().producer_heartbeat_time, 100);
  EXPECT_EQ(d.values().cable_actuation_unit.encoder_counts_per_motor_revolution,
            4000u);
  EXPECT_EQ(d.values().cable_actuation_unit.maximum_tension, 250.0f);
  EXPECT_EQ(d.values().consumer_heartbeat_time[0], 0x007F012Cu);
  EXPECT_EQ(d.values().modes_of_operation, -1);
  EXPECT_EQ(std::string(d.values().manufacturer_device_name,
                        sizeof(d.values().manufacturer_device_name)),
            "cdra module controller");
  test_od::Dictionary t;
  EXPECT_EQ(t.values().wide_values.big_signed, -5);
  EXPECT_EQ(t.values().wide_values.big_unsigned, UINT64_C(0x0102030405060708));
  EXPECT_EQ(t.values().wide_values.precise, 0.25);
  const uint8_t key[3] = {0xA1, 0xB2, 0xC3};
  EXPECT_EQ(std::memcmp(t.values().wide_values.key, key, 3), 0);
}

TEST(ObjectDictionary, NodeIdRelativeDefaultsAddTheNodeId) {
  od::Dictionary d;
  d.od().LoadDefaults(OdArea::kAll, 3);
  EXPECT_EQ(d.values().cob_id_emcy, 0x83u);
  EXPECT_EQ(d.values().sdo_server_parameter.cob_id_client_to_server_rx, 0x603u);
  EXPECT_EQ(d.values().tpdo2_communication_parameter.cob_id_used_by_tpdo,
            0x40000283u);
  EXPECT_EQ(d.values().cob_id_sync, 0x80u);  // not relative
}

TEST(ObjectDictionary, LoadDefaultsTouchesOnlyItsArea) {
  od::Dictionary d;
  d.values().producer_heartbeat_time = 5;
  d.values().loop_gains.position_kp = 1.0f;
  d.od().LoadDefaults(OdArea::kCommunication, 1);
  EXPECT_EQ(d.values().producer_heartbeat_time, 100);
  EXPECT_EQ(d.values().loop_gains.position_kp, 1.0f);
  d.od().LoadDefaults(OdArea::kApplication, 1);
  EXPECT_EQ(d.values().loop_gains.position_kp,
            od::kDefaults.loop_gains.position_kp);
}

TEST(ObjectDictionary, ChecksLengths) {
  test_od::Dictionary d;
  ObjectDictionary& od = d.od();
  const uint8_t data[16] = {};
  const OdEntry& u16 = *od.Find(0x2010, 1);
  EXPECT_EQ(od.CheckValue(u16, data, 2), SdoAbort::kNone);
  EXPECT_EQ(od.CheckValue(u16, data, 1), SdoAbort::kLengthMismatch);
  EXPECT_EQ(od.CheckValue(u16, data, 4), SdoAbort::kLengthMismatch);
  const OdEntry& name = *od.Find(0x2040, 0);  // capacity 12
  EXPECT_EQ(od.CheckValue(name, data, 3), SdoAbort::kNone);
  EXPECT_EQ(od.CheckValue(name, data, 12), SdoAbort::kNone);
  EXPECT_EQ(od.CheckValue(name, data, 13), SdoAbort::kLengthTooHigh);
}

template <typename T>
SdoAbort Check(ObjectDictionary& od, uint16_t index, uint8_t sub, T value) {
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  return od.CheckValue(*od.Find(index, sub), bytes, sizeof(T));
}

TEST(ObjectDictionary, ChecksLimits) {
  test_od::Dictionary d;
  ObjectDictionary& od = d.od();
  // REAL32 Gain in [0, 10].
  EXPECT_EQ(Check(od, 0x2012, 0, 0.0f), SdoAbort::kNone);
  EXPECT_EQ(Check(od, 0x2012, 0, 10.0f), SdoAbort::kNone);
  EXPECT_EQ(Check(od, 0x2012, 0, 10.5f), SdoAbort::kValueTooHigh);
  EXPECT_EQ(Check(od, 0x2012, 0, -0.5f), SdoAbort::kValueTooLow);
  EXPECT_EQ(Check(od, 0x2012, 0, std::numeric_limits<float>::quiet_NaN()),
            SdoAbort::kInvalidValue);
  // INTEGER16 in [-100, 0x0064].
  EXPECT_EQ(Check(od, 0x2041, 0, int16_t{-100}), SdoAbort::kNone);
  EXPECT_EQ(Check(od, 0x2041, 0, int16_t{-101}), SdoAbort::kValueTooLow);
  EXPECT_EQ(Check(od, 0x2041, 0, int16_t{101}), SdoAbort::kValueTooHigh);
  // BOOLEAN is 0 or 1.
  EXPECT_EQ(Check(od, 0x2030, 4, uint8_t{1}), SdoAbort::kNone);
  EXPECT_EQ(Check(od, 0x2030, 4, uint8_t{2}), SdoAbort::kValueTooHigh);
  // The real dictionary: INTEGER8 Modes of operation in [-3, 6] (6 homing;
  // the application refuses 0..5, app.cc).
  od::Dictionary real;
  EXPECT_EQ(Check(real.od(), 0x6060, 0, int8_t{-3}), SdoAbort::kNone);
  EXPECT_EQ(Check(real.od(), 0x6060, 0, int8_t{6}), SdoAbort::kNone);
  EXPECT_EQ(Check(real.od(), 0x6060, 0, int8_t{7}), SdoAbort::kValueTooHigh);
  EXPECT_EQ(Check(real.od(), 0x6060, 0, int8_t{-4}), SdoAbort::kValueTooLow);
  EXPECT_EQ(Check(real.od(), 0x2030, 1, uint32_t{0}), SdoAbort::kValueTooLow);
}

TEST(ObjectDictionary, StringsReportTheirLengthAndArePadded) {
  test_od::Dictionary d;
  const OdEntry& name = *d.od().Find(0x2040, 0);
  EXPECT_EQ(d.od().ValueSize(name), 3u);  // "abc"
  const uint8_t longer[5] = {'h', 'e', 'l', 'l', 'o'};
  d.od().Store(name, longer, 5);
  const uint8_t shorter[2] = {'h', 'i'};
  d.od().Store(name, shorter, 2);
  EXPECT_EQ(d.od().ValueSize(name), 2u);
  EXPECT_EQ(d.values().name[2], 0);
  EXPECT_EQ(d.values().name[4], 0);
  const OdEntry& key = *d.od().Find(0x2030, 5);  // OCTET_STRING: all bytes
  EXPECT_EQ(d.od().ValueSize(key), 3u);
}

TEST(ObjectDictionary, PersistedEntriesFollowStorageLocation) {
  size_t persisted = 0;
  for (size_t i = 0; i < od::kTable.count; ++i) {
    const OdEntry& e = od::kTable.entries[i];
    if ((e.flags & kOdPersist) == 0) continue;
    ++persisted;
    EXPECT_NE(e.flags & kOdWritable, 0) << std::hex << e.index;
    EXPECT_TRUE(InArea(e.index, OdArea::kCommunication) ||
                InArea(e.index, OdArea::kApplication));
  }
  // Heartbeat times and the PDO parameters, the geometry and the gains.
  EXPECT_EQ(od::kTable.entries[0].flags & kOdPersist, 0);  // 0x1000
  EXPECT_GT(persisted, 100u);
  EXPECT_NE(od::Dictionary().od().Find(0x1017, 0)->flags & kOdPersist, 0);
  EXPECT_EQ(od::Dictionary().od().Find(0x2200, 1)->flags & kOdPersist, 0);
}

}  // namespace
}  // namespace cdra::canopen
