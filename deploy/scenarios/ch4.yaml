# The permanent-magnet bench (format: docs/bench.md "The magnet bench"): seed ch.4 sec. III (figs 6-8) and ch.5's
# lateral push, flown on the simulated magnet rig (plant_magnet.yaml: the 25.4 mm N42 magnet on the robot, the
# rolling sphere of ch.4 fig.4(c) on the floor). One magnet task per segment, made relative to where the previous
# segment left the device; each segment's task replaces the one before (the magnet moves straight on to its next
# pose), and a final cancel retracts it. Positions mm (path_mm and trajectory: from the device's position at the
# segment start; offset_mm: p, the device relative to the magnet), rates rad/s.
#
# The order keeps the sphere inside the drive's device box (+-100 mm) and every magnet pose inside the arm's box
# (+-150 mm, z 50-300 mm), flown in this order: (a) +x 60 mm, (b) -x 110 mm, (d) toward +y along an arc, (c) +x
# 130 mm, (e) -y, -x, +y, +x. Each direction turns by at most 90 deg from the one before (the drive turns the axis
# at <= 1 rad/s, so a reversal would take 3 s of the next row).
# A synchronous sphere rolls at r |w| (r = 6.35 mm) with |w| the field's mean rate, which in the radial
# position is the magnet's.
#
# Rows that need the threaded capsule in a lumen (fig.6) name device capsule1 and a plant with a `lumen`: on this
# plant they are skipped (the table says why) and take no time; another plant configuration runs them.
name: ch4 sec. III and ch5, permanent-magnet rig
description: "relative placement 150 mm above (fig.7 geometry), a stationary magnet (fig.7(a)), the rectangular detour (fig.7(b)), a fixed actuator axis along a curved path (fig.8), ch.5's lateral law vs a constant spin"
device: sphere1
match_timeout: 30
pose_timeout: 10      # s to wait for the localization's poses (when localization_magnet.yaml exists) before relaying

segments:
  # ---- fig.6: the threaded capsule in the lumen (needs the capsule plant) ----------------------------------------
  - name: capsule radial (fig.6(a))
    figure: ch.4 fig.6(a)
    device: capsule1
    requires: {device: capsule1, plant_key: lumen}
    task: {placement: relative, direction: [0, -1, 0], offset_mm: [0, 0, -125], spin_rate: 5}   # along the lumen
    duration: 20
    rows:
      - name: (f) capsule, p = [0, 0, -125] mm, 5 rad/s
        window: [6, 20]
        expect: {axis_error_deg: 0.5, min_speed_mm_s: 2.0}    # the seed measured 3.4 mm/s
  - name: capsule non-intuitive (fig.6(b))
    figure: ch.4 fig.6(b)
    device: capsule1
    requires: {device: capsule1, plant_key: lumen}
    task: {placement: relative, field_axis: [0, -1, 0], direction: [0, -1, 0], offset_mm: [0, -72.2, -102], spin_rate: 5}
    duration: 20
    rows:
      - name: (g) capsule, p = [0, -72.2, -102] mm (eq 5 axis)
        window: [6, 20]
        expect: {axis_error_deg: 0.5}                          # the seed measured 1.5 mm/s

  # ---- (a) relative placement: the magnet held 150 mm above the sphere ------------------------------------------
  - name: roll +x, magnet 150 mm above
    figure: ch.4 fig.7 (relative)
    task: {placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150], spin_rate: 1.0}
    duration: 10
    rows:
      - name: (a) relative, 150 mm above
        window: [4, 10]        # after the magnet turned its axis (<= 1 rad/s) and the sphere spun up
        expect: {axis_error_deg: 0.5, min_speed_mm_s: 3.2}     # r w = 6.35 mm/s synchronous

  # ---- (b) fig.7(a): the magnet stationary, its axis from eq 5 at every step ------------------------------------
  - name: roll -x under a stationary magnet
    figure: ch.4 fig.7(a)
    task:
      placement: trajectory
      trajectory: [{position_mm: [-40, 0, 150]}]   # one point: the magnet stays there; the sphere passes under it
      field_axis: [0, -1, 0]                       # z x (-x): rolling toward -x
      direction: [-1, 0, 0]
      spin_rate: 0.8
    duration: 26
    rows:
      - name: (b) stationary magnet
        window: [4, 26]
        expect: {axis_error_deg: 0.5, min_speed_mm_s: 2.5}     # r w = 5.1 mm/s

  # ---- (d) fig.8: the actuator axis fixed, the position from eq 13, along a curved path -------------------------
  # Flown from where (b) left the sphere (x ~ -50 mm): the magnet first goes to its solution spinning slowly, then
  # 4 s straight at heading 110 deg (the approach: the sphere takes the heading), then an arc turning left to
  # heading 145 deg. Of the two eq 13 solutions above the floor the planner takes the one with the larger mean
  # force along the motion (magnet_placement.h); over headings 110-145 deg that is always the same one (the magnet
  # ~30 mm to +x and ~60 mm to +y of the sphere, 135 mm up, turning to -10, +100, 115 mm), with a margin of ~50 %
  # over the other (~130 mm to -x, low), which with the +-0.15 m arm box of this plant is also out of reach. Near
  # headings of 0, 90, 180 and 270 deg the two scores tie and the planner, which picks anew every tick, shuttles
  # the magnet between them (reported; docs/bench.md), so the arc keeps away from them.
  - name: place the magnet, fixed actuator axis
    task:                                     # a slow spin while the magnet travels to its solution (~120 mm)
      placement: fixed_axis
      actuator_axis: [-0.71, 0, 0.71]
      distance_mm: 150
      path_mm: [[0, 0, 0], [-13.7, 37.6, 0]]
      spin_rate: 0.05
    duration: 4
  - name: approach, fixed actuator axis
    task:
      placement: fixed_axis
      actuator_axis: [-0.71, 0, 0.71]
      distance_mm: 150
      path_mm: [[0, 0, 0], [-13.7, 37.6, 0]]  # 40 mm, longer than the 4 s cover: the next task takes over first
      spin_rate: 0.4
    duration: 4
  - name: curved path, fixed actuator axis
    figure: ch.4 fig.8(a)
    task:
      placement: fixed_axis
      actuator_axis: [-0.71, 0, 0.71]
      distance_mm: 150
      # radius 50 mm from heading 110 deg to 145 deg (7 chords, 30.5 mm); w_h = z x tangent, perpendicular to it
      path_mm: [[0, 0, 0], [-1.7, 4.0, 0], [-3.7, 7.9, 0], [-6.0, 11.6, 0], [-8.7, 15.0, 0], [-11.6, 18.3, 0],
                [-14.8, 21.2, 0], [-18.3, 23.9, 0]]
      spin_rate: 0.4           # 2.5 mm/s: the magnet's solution moves ~150 mm per radian of heading
    duration: 16
    rows:
      - name: (d) fixed axis [-0.71, 0, 0.71], |p| = 150 mm
        window: [1, 16]        # the planner ends the task at the path's end (~12 s)
        expect: {perpendicular_deg: 2.0, axis_error_deg: 2.0, end_within_mm: 15}   # the issue's 2 deg

  # ---- (c) fig.7(b): the rectangular detour (the seed's 3.16 and 9.47 mm/s; the jog scaled to 60 mm) ---------
  # (d) ends with the drive's retract (the path's end), so the magnet first comes back over the sphere and takes the
  # detour's axis, spinning slowly, so the straight leg is flown settled, not while the magnet is still arriving.
  - name: place the magnet over the detour's start
    task:
      placement: trajectory
      trajectory: [{position_mm: [-10, 0, 150]}]
      field_axis: [0, 1, 0]
      direction: [1, 0, 0]
      spin_rate: 0.05
    duration: 5
  - name: detour
    figure: ch.4 fig.7(b)
    task:
      placement: trajectory
      trajectory:
        - {position_mm: [-10, 0, 150]}
        - {position_mm: [20, 0, 150], speed_mm_s: 3.16}   # t = 9.49 s
        - {position_mm: [20, 0, 210], speed_mm_s: 9.47}   # up: 15.83 s
        - {position_mm: [60, 0, 210], speed_mm_s: 3.16}   # across: 28.49 s
        - {position_mm: [60, 0, 150], speed_mm_s: 9.47}   # down: 34.83 s
        - {position_mm: [90, 0, 150], speed_mm_s: 3.16}   # 44.32 s
      field_axis: [0, 1, 0]       # the seed's fixed w_h (fig.7: [-1, 0, 0] in its frame): rolling toward +x
      direction: [1, 0, 0]
      spin_rate: 0.45             # 210 mm up eq 20 allows 0.9 x 0.71 rad/s; the sphere rolls 2.86 mm/s
    duration: 46
    rows:
      - name: (c) detour, straight leg
        window: [2, 9.4]        # the magnet in place already; 2 s for the sphere to take the new rate
        expect: {axis_error_deg: 0.5, min_speed_mm_s: 1.4}
      - name: (c) detour, up-across-down
        window: [9.6, 34.8]
        expect: {axis_error_deg: 0.5, speed_vs: "(c) detour, straight leg", speed_tolerance: 0.3}

  # ---- (e) ch.5: the lateral law vs a constant spin, and the online gain search -----------------------------------
  # The sphere 150 mm below the magnet is ch.5 fig.2's geometry: K = mu0 |m| |M| / (8 pi d^3 c) = 1.96 rad/s
  # (|m| 0.296 A m^2, |M| 12.6 A m^2, c_roll 2.815e-5 N m s), and the law's mean rate is 2 pi 0.4129 K_hat =
  # 2.594 K_hat. ch.5: the law's mean attraction falls (and its lateral force grows) as K_hat -> K; at K_hat << K it
  # stays close to a constant spin's. A constant spin of the law's mean rate at K_hat = 0.9 K (4.6 rad/s) is above
  # the sphere's step-out (~2 K at the weakest field; eq 20 allows 1.96 rad/s), so the comparison at the same mean
  # rate is made at 1.5 rad/s (K_hat/K = 0.29), and the attraction bound at K_hat/K = 0.9 against the constant
  # 1.5 rad/s (the fastest synchronous constant spin below the planner's 0.9 x eq 20 cap).
  - name: lateral law near K
    figure: ch.5 eq 3
    task: {placement: relative, direction: [0, -1, 0], offset_mm: [0, 0, -150], spin_rate: 4.6, profile: lateral_law}
    duration: 5
    rows:
      - name: (e) lateral law, mean 4.6 rad/s (K_hat/K 0.9)
        window: [2, 5]         # short: the sphere rolls ~26 mm/s
        expect: {axis_error_deg: 0.5, attraction_vs: "(e) constant 1.5 rad/s", attraction_ratio: 0.5}
  - name: constant spin, magnet above
    figure: ch.5 (constant)
    task: {placement: relative, direction: [-1, 0, 0], offset_mm: [0, 0, -150], spin_rate: 1.5, profile: constant}
    duration: 9
    rows:
      - name: (e) constant 1.5 rad/s
        window: [3, 9]
        expect: {axis_error_deg: 0.5, min_speed_mm_s: 4.8}      # r w = 9.5 mm/s
  - name: lateral law at the same mean rate
    figure: ch.5 eq 3
    task: {placement: relative, direction: [0, 1, 0], offset_mm: [0, 0, -150], spin_rate: 1.5, profile: lateral_law}
    duration: 9
    rows:
      - name: (e) lateral law, mean 1.5 rad/s (K_hat/K 0.29)
        window: [3, 9]
        expect: {axis_error_deg: 0.5, speed_vs: "(e) constant 1.5 rad/s", speed_tolerance: 0.3}
  - name: lateral search, magnet above
    figure: ch.5 (K search)
    task: {placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150], spin_rate: 5.0, profile: lateral_search}
    duration: 14
    rows:
      - name: (e) lateral search, up to 5 rad/s
        window: [4, 14]
        expect: {axis_error_deg: 0.5, min_speed_mm_s: 1.5}
