# cdra bus configuration: what is not a property of one node's object dictionary.
# The object dictionary itself (SYNC period 0x1006, heartbeat 0x1017, host node id and
# consumer time 0x1016, PDOs) is declared only in cdra.eds; this file never repeats it.
format: cdra-bus/1

bitrate: 1000000            # classic CAN, 11-bit identifiers

# The default node id of each module controller (one firmware image; the role follows the
# id) is the module roster's: arm/roster.yaml.

host:
  # The host's own heartbeat (COB-ID 0x700 + the host node id of 0x1016 sub 1). It must be
  # well below the nodes' consumer time (0x1016 bits 0-15) so that one late frame is no fault.
  heartbeat_period_ms: 100

# A node aborts a segmented SDO transfer with 0x05040000 when the client sends nothing
# for this long between segments.
sdo_server_timeout_ms: 1000

budget:
  limit: 0.60               # worst-case bus load of the default configuration
  # Room for on-demand traffic that no PDO parameter bounds: SDO requests and responses
  # and NMT commands, counted as this many 8-byte frames per second on the whole bus.
  allowance_frames_per_s: 100
