# The thesis prototype arm (Kurbanhusen 2008, §3.4, Fig. 3.9), with the joint
# limits of §4.5. Format: docs/arm-file.md. Lengths mm, angles deg.
#
# Every point is relative to its module's joint centre: base points in the
# module's base frame, platform points in its platform frame. The thesis gives
# the shoulder base points in {O} and the wrist base points relative to E, so
# p_os = (0, 0, 72) and p_ew = (0, 0, 200) are subtracted here; the comments
# keep the thesis values.
#
# Mass properties: the thesis gives only the whole arm's weight, about 1 kg
# (§5.2.5), with the actuators on the base (§2.3); the split over the links
# and the centres of mass are our estimates. Each module's `mass` is the link
# its platform carries, com in mm in the platform frame. The prototype stands
# on its base, the arm pointing up (+z) at home: gravity is -z in {O}.
format: cdra-arm/1
name: thesis prototype (Fig. 3.9)
units: {length: mm, angle: deg}
gravity: [0, 0, -9.80665]                     # m/s^2, in {O}

modules:
  shoulder:                      # 3-3 six-cable
    joint: spherical
    mount: {translation: [0, 0, 72]}          # p_os
    limits: {theta: [0, 140], sigma: [-90, 90]}
    mass: {kg: 0.45, com: [0, 0, 170]}        # upper arm with the elbow's base
    cables:                                   # thesis b_s in {O}
      - {base: [0, 129, -72], platform: [42.4, 24.5, 51]}        # b_s1 (0,129,0), p_s1
      - {base: [0, 129, -72], platform: [-42.4, 24.5, 51]}       # b_s2 = b_s1, p_s2
      - {base: [-111.7, -64.5, -72], platform: [-42.4, 24.5, 51]}  # b_s3, p_s3 = p_s2
      - {base: [-111.7, -64.5, -72], platform: [0, -49, 51]}     # b_s4 = b_s3, p_s4
      - {base: [111.7, -64.5, -72], platform: [0, -49, 51]}      # b_s5, p_s5 = p_s4
      - {base: [111.7, -64.5, -72], platform: [42.4, 24.5, 51]}  # b_s6 = b_s5, p_s6 = p_s1
  elbow:                         # 2-2 two-cable, rotation about y
    joint: revolute
    mount: {translation: [0, 0, 300]}         # p_se
    limits: {alpha: [0, 140]}
    mass: {kg: 0.35, com: [0, 0, 110]}        # forearm with the wrist's base
    cables:                                   # thesis b_e relative to E
      - {base: [-55, 0, 57], platform: [-51.5, 0, 80]}
      - {base: [19, 0, -82], platform: [28.5, 0, 80]}
  wrist:                         # 3-3 six-cable
    joint: spherical
    mount: {translation: [0, 0, 200]}         # p_ew
    limits: {theta: [0, 90], sigma: [-80, 80]}
    mass: {kg: 0.2, com: [0, 0, 50]}          # hand: platform and tool flange
    cables:                                   # thesis b_w relative to E
      - {base: [39, 22.5, -50], platform: [34.6, -20, 50]}       # b_w1 (39,22.5,150), p_w1
      - {base: [39, 22.5, -50], platform: [0, 40, 50]}           # b_w2 = b_w1, p_w2
      - {base: [-39, 22.5, -50], platform: [0, 40, 50]}          # b_w3, p_w3 = p_w2
      - {base: [-39, 22.5, -50], platform: [-34.6, -20, 50]}     # b_w4 = b_w3, p_w4
      - {base: [0, -45, -50], platform: [-34.6, -20, 50]}        # b_w5, p_w5 = p_w4
      - {base: [0, -45, -50], platform: [34.6, -20, 50]}         # b_w6 = b_w5, p_w6 = p_w1

tool: {translation: [0, 0, 75]}               # p_wf
