# cdra error codes: the single declaration of EMCY codes, error-register bits and SDO
# abort codes. Firmware tables, host decoders, the DBC's value tables and the frame test
# vectors are all generated from or checked against this file.
format: cdra-errors/1

# Error register 0x1001 (CiA 301 7.5.2.2): bit numbers.
error_register_bits:
  generic: 0
  current: 1
  voltage: 2
  temperature: 3
  communication: 4
  device_profile: 5
  manufacturer: 7

# EMCY frame (COB-ID 0x1014, DLC 8), all fields little-endian:
#   bytes 0-1  error code (below)
#   byte  2    error register 0x1001 after the event
#   byte  3    item: the cable (1..6), joint (1..3) or PDO number the code names, else 0
#   bytes 4-7  value: REAL32 in the code's unit, or UNSIGNED32 where value.type is u32;
#              0 where the code has no value
emcy_frame:
  dlc: 8
  item_byte: 3
  value_bytes: [4, 8]

# Each code: name (identifier), register (error-register bits it sets while active),
# fault (true: the module's state machine latches FAULT until a fault reset, 0x6040 bit 7;
# heartbeat_lost only where 0x6007 asks for it),
# item (what byte 3 names), value (type and unit of bytes 4-7), when (the condition).
emcy:
  - code: 0x0000
    name: error_reset
    register: []
    fault: false
    item: none
    value: none
    when: every active error is cleared (fault reset, or the condition ended)
  - code: 0x5530
    name: storage_invalid
    register: [generic]
    fault: false
    item: none
    value: none
    when: at boot, both stored parameter copies failed their CRC; factory defaults loaded
  - code: 0x6100
    name: loop_overrun
    register: [generic]
    fault: true
    item: none
    value: {type: real32, unit: control periods}
    when: while the drives are on, the 1 kHz control step missed its deadline past the
      overrun budget (0x2080 sub 1, 2), so the loops left the cables uncommanded that long;
      a single step late by more than sub 1 periods, or lateness repeated faster than the
      budget drains (value = the missed periods counted)
  - code: 0x6320
    name: parameter_error
    register: [generic, device_profile]
    fault: true
    item: none
    value: none
    when: enable operation requested with an unusable configuration (joint type 0, fewer
      than n+1 cables, or geometry the kinematics rejects)
  - code: 0x8110
    name: can_overrun
    register: [generic, communication]
    fault: false
    item: none
    value: none
    when: a received CAN frame was lost (receive queue full)
  - code: 0x8120
    name: can_error_passive
    register: [generic, communication]
    fault: false
    item: none
    value: none
    when: the CAN controller entered error-passive
  - code: 0x8130
    name: heartbeat_lost
    register: [generic, communication]
    fault: true
    item: none
    value: {type: u32, unit: node id}
    when: the host heartbeat (0x1016 sub 1) was not received within the consumer time;
      active until it is received again. The drive reacts as 0x6007 says (default 3, quick
      stop, the cables held; 1 latches this fault), 0x1029 sub 1 selects the NMT reaction
  - code: 0x8140
    name: bus_off_recovered
    register: [generic, communication]
    fault: false
    item: none
    value: none
    when: the CAN controller recovered from bus-off
  - code: 0x8210
    name: pdo_length
    register: [generic, communication]
    fault: false
    item: rpdo
    value: {type: u32, unit: bytes}
    when: an RPDO arrived with fewer data bytes than its mapping; it is not processed
      (value = the received DLC)
  - code: 0x8220
    name: pdo_length_exceeded
    register: [generic, communication]
    fault: false
    item: rpdo
    value: {type: u32, unit: bytes}
    when: an RPDO arrived with more data bytes than its mapping; it is not processed
      (value = the received DLC; the default RPDO1 maps all 8 bytes, so only a shorter
      mapping can see it)
  - code: 0x8240
    name: sync_length
    register: [generic, communication]
    fault: false
    item: none
    value: {type: u32, unit: bytes}
    when: a SYNC arrived with a DLC other than 0 (no SYNC counter is configured); it is
      ignored (value = the received DLC)
  - code: 0x8250
    name: rpdo_timeout
    register: [generic, communication]
    fault: false
    item: rpdo
    value: none
    when: an RPDO with a non-zero event timer (deadline) was not received in time
  - code: 0x8611
    name: following_error
    register: [generic, device_profile]
    fault: true
    item: cable
    value: {type: real32, unit: mm}
    when: a cable's length error exceeded the following-error window (0x2060 sub 3)
  - code: 0xFF01
    name: tension_high
    register: [generic, manufacturer]
    fault: true
    item: cable
    value: {type: real32, unit: N}
    when: a cable's measured tension exceeded the maximum tension (0x2060 sub 2)
  - code: 0xFF02
    name: tension_low
    register: [generic, manufacturer]
    fault: true
    item: cable
    value: {type: real32, unit: N}
    when: while operation is enabled, a cable's tension fell below the minimum (0x2060 sub 1)
  - code: 0xFF03
    name: fk_residual
    register: [generic, manufacturer]
    fault: true
    item: none
    value: {type: real32, unit: mm}
    when: the FK residual over all cables exceeded its limit (0x2060 sub 4), so the redundant
      cable lengths disagree and a sensor or a cable is faulty
  - code: 0xFF04
    name: joint_limit
    register: [generic, manufacturer]
    fault: true
    item: joint
    value: {type: real32, unit: rad}
    when: a measured joint angle left its limits (0x2020, 0x2021)
  - code: 0xFF05
    name: setpoint_rejected
    register: [generic, manufacturer]
    fault: false
    item: joint
    value: {type: real32, unit: rad}
    when: a joint setpoint outside the joint limits, or at a pose where the module's cables
      are not tension-closed (thesis 4.3.3), was received; the previous setpoint is kept
      (item = the offending joint and value = the requested angle; item 0 and value NaN
      for a pose without tension closure)
  - code: 0xFF06
    name: estop
    register: [generic, manufacturer]
    fault: false
    item: none
    value: none
    when: the emergency-stop input is active; the module quick-stops with its cables held
      (drives on, not a fault), and cannot be enabled again until the input is released
  - code: 0xFF10
    name: cable_lost
    register: [generic, manufacturer]
    fault: false
    item: cable
    value: {type: real32, unit: mm}
    when: a cable was judged lost (0x20A0; its tension near zero while its drum wound it in
      past its reference) and the remaining cables hold the module at the pose (tension-closed,
      and carrying the known moment with every cable at the lower level 0x2070 sub 1 or above);
      the module goes on in degraded mode without it (0x2208; value = how far it wound in past
      its reference)
  - code: 0xFF11
    name: cable_lost_no_closure
    register: [generic, manufacturer]
    fault: false
    item: cable
    value: {type: real32, unit: mm}
    when: a cable was judged lost (as cable_lost) and the remaining cables cannot hold the
      module at the pose; the module quick-stops holding the remaining cables (0x603F = this
      code), on position where they are not tension-closed, on their tension loops at the lower
      level (limp but taut) where they are closed only at a wider spread of tensions
  - code: 0xFF12
    name: collision
    register: [generic, manufacturer]
    fault: false
    item: none
    value: {type: real32, unit: N mm}
    when: the external moment estimated from the measured tensions (0x2209) exceeded the
      collision threshold (0x20A1 sub 1) for sub 3; the module reacts as sub 2 says (yield
      or quick stop; 0x603F = this code); value = the estimate's magnitude

# SDO abort codes (CiA 301 7.2.4.3.17) the server sends, and when.
sdo_abort:
  - code: 0x05030000
    name: toggle_bit
    when: a segment's toggle bit did not alternate
  - code: 0x05040000
    name: timeout
    when: a segmented transfer stalled longer than bus.yaml sdo_server_timeout_ms
  - code: 0x05040001
    name: command_specifier
    when: an unknown or unsupported client command specifier (including block transfers,
      not yet served), or a request whose DLC is not 8 (multiplexer from the bytes present,
      zero where absent)
  - code: 0x06010001
    name: write_only
    when: upload of a write-only object (none in v1 of the dictionary)
  - code: 0x06010002
    name: read_only
    when: download to a ro or const object
  - code: 0x06020000
    name: no_object
    when: the index does not exist
  - code: 0x06070010
    name: length_mismatch
    when: a download whose size (indicated or transferred) differs from a numeric object's size
  - code: 0x06070012
    name: length_too_high
    when: a download longer than a string object's capacity
  - code: 0x06070013
    name: length_too_low
    when: a download to a string object that ends before the size it indicated
  - code: 0x06090011
    name: no_subindex
    when: the index exists but the sub-index does not
  - code: 0x06090030
    name: invalid_value
    when: a value outside an enumeration (joint type 2; capture control 2 written by the host; modes of
      operation 0 to 5)
  - code: 0x06090031
    name: value_too_high
    when: a value above the object's HighLimit
  - code: 0x06090032
    name: value_too_low
    when: a value below the object's LowLimit
  - code: 0x08000000
    name: general
    when: any other failure (storage write error)
  - code: 0x08000020
    name: store_signature
    when: 0x1010 or 0x1011 written with a value other than the 'save' or 'load' signature
  - code: 0x08000022
    name: device_state
    when: a configuration object (0x2000-0x2086, 0x20A0-0x20A1, PERSIST_APP) written while operation is enabled
