# The modules of a cdra arm, in chain order from the base (thesis §3.4), with their joints
# and default node ids: the one declaration of the roster (docs/arm-file.md, "The module
# roster"). It lives in the arm package because everything that names a module can depend
# on this package without a cycle: the arm file (one section per module), the protocol
# (node ids; the DBC's and the budget's names), the host, and the firmware and the sim
# through a generated header (tools/gen_roster_header.py). The cable counts are not here:
# they are the arm file's, one arm's choice. A module reports its role (0x2000 sub 3) as
# its position here plus 1 (0: another module).
format: cdra-roster/1
modules:
  - {name: shoulder, joint: spherical, node_id: 1}
  - {name: elbow, joint: revolute, node_id: 2}
  - {name: wrist, joint: spherical, node_id: 3}
