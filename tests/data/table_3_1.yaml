# Table 3.1 of the thesis (Kurbanhusen 2008, §3.4.1, "Simulation results for the inverse kinematics
# of the 7-DOF CDRA"), as printed: for each desired tool-tip pose, the top three rows of T_OF
# (rotation to four decimals, position in mm) and the cable lengths the thesis' IK gives (mm,
# rounded to 0.1 mm): L_S1-L_S6, L_E1-L_E2, L_W1-L_W6.
#
# The one copy of the table: tests/host/host_testing.py reads it, and tools/gen_table_3_1_header.py
# turns it into cdra/generated/table_3_1.h for tests/core/arm_ik_test.cc at build time
# (tests/core/CMakeLists.txt).
poses:
  i:
    pose:
      - [0.6155, -0.2282, 0.7544, 0]
      - [0.1970, 0.9713, 0.1330, 0]
      - [-0.7631, 0.0668, 0.6428, 572]
    lengths:
      shoulder: [173.9, 156.8, 142.1, 147.2, 178.5, 189.4]
      elbow: [89.6, 127.2]
      wrist: [85.9, 98.8, 108.7, 123.8, 114.4, 104.8]
  ii:
    pose:
      - [0.8206, 0.1087, 0.5610, -25]
      - [-0.0498, 0.9916, -0.1193, 75]
      - [-0.5693, 0.0699, 0.8192, 522]
    lengths:
      shoulder: [158.4, 154.2, 123.9, 153.2, 184.7, 201.9]
      elbow: [118.9, 100.7]
      wrist: [108.7, 118.7, 118.0, 105.3, 95.1, 94.9]
  iii:
    pose:
      - [0.0911, -0.1361, 0.9865, 300]
      - [-0.0224, 0.9901, 0.1386, -100]
      - [-0.9956, -0.0348, 0.0872, 372]
    lengths:
      shoulder: [180.7, 176.4, 174.8, 154.4, 159.5, 152.1]
      elbow: [125.8, 92.9]
      wrist: [111.5, 94.5, 102.4, 102.4, 119.4, 115.5]
  iv:
    pose:
      - [0.8434, -0.0886, -0.5299, -75]
      - [0.1045, 0.9945, 0, -100]
      - [0.5270, -0.0554, 0.8480, 572]
    lengths:
      shoulder: [184.6, 164.9, 141.7, 139.6, 169.9, 185.3]
      elbow: [94.1, 123.7]
      wrist: [128.8, 104.4, 68.2, 68.1, 85.2, 119.5]
