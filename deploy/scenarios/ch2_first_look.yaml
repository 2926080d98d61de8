# A lab user's first look at the seed's ch.2 sec.4.4 experiments (format: docs/bench.md): the default of
# deploy/bench.sh, so that a fresh clone shows its first table and picture within 10 minutes (issue 12). The same
# figures as ch2.yaml (`deploy/bench.sh --full`), at the same speeds and directions, each flown once in open loop
# and once in closed loop, only shorter:
#   fig.7  0.1 mm/s at 30 deg above and 30 deg below the horizontal (towards -x), 12 s each (ch2.yaml: 15 s)
#   fig.8  U-turn at a constant 0.2 mm/s through 180 deg in 15 s, as in ch2.yaml, with 8 s straight legs (10 s)
#   fig.6  0.35 mm/s horizontal reached in 0.05 mm/s steps every second (fig.6b), held 12 s (20 s)
# then in closed loop: hold 10 s, the 7 mm path at 0.35 mm/s and 1.5 mm at +/-30 deg (as ch2.yaml), the U-turn
# of radius 1 mm with 1 mm straight legs (2 mm). Left out: ch2.yaml's 3 mm square (not a seed figure) and
# three of its four re-centring segments; one re-centre remains, before the closed loop. 105 s open loop + 24 s
# re-centre + 106 s closed loop = 235 s (ch2.yaml: 473 s).
# Every window is still the segment's last 60 % after its ramp (>= 3.6 s of steady flight at 200 Hz of ground
# truth), every ramp stays below the planner's acceleration cap (planner.yaml limits.max_acceleration,
# 1e-4 m/s^2), and every closed-loop row keeps ch2.yaml's bounds (hold within 50 um, cross-track < 0.1 mm, steady
# speed within 3 %): the table is measured on this flight exactly as on the full one.
# Sized for the nominal fluid: without ch2.yaml's re-centring between the figures, a plant fluid the planner does
# not know (--viscosity-scale 1.15 climbs ~0.05 mm/s while hovering) can carry the device out of the cameras'
# +/-7.4 mm vertical view before the closed loop; fly those with --full.
# Where the device goes (nominal fluid, mm from the start point, cameras: about +/-9.9 across, the swimmer reaches
# 2.7 mm from O_h): fig.7 to x -1.9, fig.8 to x -3.3 and y +1.9, back to x -1.4, fig.6 to x +5.3; the re-centre
# to (4.4, 0, 0); the closed loop from there to x -5.2 and back.
name: ch2 figs 6-8, first look (open and closed loop)
description: "hover, 0.1 mm/s at +/-30 deg (fig.7), U-turn at 0.2 mm/s (fig.8), 0.35 mm/s horizontal (fig.6); then the same with position feedback. Short version: deploy/bench.sh --full flies ch2.yaml"
device: swimmer1
rate_hz: 20           # velocity commands per second
match_timeout: 30     # s to wait for the planner and the plant
enable_drive: true
goal_tolerance_um: 30 # PositionGoal.tolerance
pose_timeout: 10      # s without a localized pose -> the closed-loop part is skipped

segments:
  # ---- open loop ------------------------------------------------------------------------------------------
  - name: hover
    figure: hover
    duration: 8
    velocity: [0, 0, 0]

  # fig.7a / 7b (towards -x)
  - name: 0.1 mm/s at +30 deg
    figure: fig.7 +30 deg
    duration: 12
    velocity: {speed: 0.1e-3, elevation_deg: 30, azimuth_deg: 180}
    ramp: 1.5
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: hover after +30 deg
    duration: 5
    velocity: [0, 0, 0]
    ramp: 1.5
  - name: 0.1 mm/s at -30 deg
    figure: fig.7 -30 deg
    duration: 12
    velocity: {speed: 0.1e-3, elevation_deg: -30, azimuth_deg: 180}
    ramp: 1.5
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: hover after -30 deg
    duration: 5
    velocity: [0, 0, 0]
    ramp: 1.5

  # fig.8 (out along -x, back along +x)
  - name: 0.2 mm/s along -x
    figure: fig.8 U-turn
    duration: 8
    velocity: {speed: 0.2e-3, elevation_deg: 0, azimuth_deg: 180}
    ramp: 3
  - name: U-turn
    figure: fig.8 U-turn
    duration: 15
    velocity: {speed: 0.2e-3, elevation_deg: 0, azimuth_deg: 180}
    turn: {to_azimuth_deg: 0}     # clockwise seen from above (through +y), constant speed
  - name: 0.2 mm/s along +x
    figure: fig.8 U-turn
    duration: 8
    velocity: {speed: 0.2e-3, elevation_deg: 0, azimuth_deg: 0}
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: hover after fig.8
    duration: 6
    velocity: [0, 0, 0]
    ramp: 3

  # fig.6 (along +x)
  - name: accelerate to 0.35 mm/s
    duration: 7
    velocity: {speed: 0.35e-3, elevation_deg: 0, azimuth_deg: 0}
    ramp: 7
    ramp_steps: 7     # 0.05 mm/s steps every second, like the seed's operator (fig.6b)
  - name: hold 0.35 mm/s horizontal
    figure: fig.6 0.35 mm/s
    duration: 12
    velocity: {speed: 0.35e-3, elevation_deg: 0, azimuth_deg: 0}
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: decelerate to hover
    duration: 7
    velocity: [0, 0, 0]
    ramp: 7
    ramp_steps: 7

  - name: re-centre before the closed loop
    recentre: {position_mm: [4.4, 0, 0], speed_mm_s: 0.2}
    duration: 24      # ~2.1 mm from the end of fig.6 (nominal fluid): 10.5 s + ramps + ~6 s to settle, + margin

  # ---- closed loop: the same figures as position goals (mm, mm/s, relative to the segment start) ----------
  - name: hold position
    figure: hover
    duration: 10
    hold: true
    expect: {hold_error_um: 50}

  # fig.6: 7 mm along -x at 0.35 mm/s, as in ch2.yaml: the speed is measured over 15-85 % of the path's 20 s,
  # from 3 s in, near the end of the reference's 3.5 s acceleration at the cap; a shorter path would measure more
  # of the acceleration
  - name: path 0.35 mm/s horizontal
    figure: fig.6 0.35 mm/s
    path:
      - {position_mm: [-7, 0, 0], speed_mm_s: 0.35}
    expect: {cross_track_um: 100, speed_error: 0.03}

  # fig.7: 1.5 mm at 0.1 mm/s, 30 deg above then 30 deg below the horizontal (towards -x), as in ch2.yaml: flown
  # 1 mm long, the follower's start lag kept the 15-85 % window's speed at 0.097 mm/s, too close to the 3 % bound
  - name: path 0.1 mm/s at +30 deg
    figure: fig.7 +30 deg
    path:
      - {position_mm: [-1.2990, 0, 0.75], speed_mm_s: 0.1}
    expect: {cross_track_um: 100, speed_error: 0.03}
  - name: path 0.1 mm/s at -30 deg
    figure: fig.7 -30 deg
    path:
      - {position_mm: [-1.2990, 0, -0.75], speed_mm_s: 0.1}
    expect: {cross_track_um: 100, speed_error: 0.03}

  # fig.8: 1 mm along +x, a half circle of radius 1 mm counter-clockwise seen from above (12 chords, as in
  # ch2.yaml), 1 mm along -x
  - name: path U-turn 0.2 mm/s
    figure: fig.8 U-turn
    path:
      - {position_mm: [1.0000, 0.0000, 0], speed_mm_s: 0.2}
      - {position_mm: [1.2588, 0.0341, 0], speed_mm_s: 0.2}
      - {position_mm: [1.5000, 0.1340, 0], speed_mm_s: 0.2}
      - {position_mm: [1.7071, 0.2929, 0], speed_mm_s: 0.2}
      - {position_mm: [1.8660, 0.5000, 0], speed_mm_s: 0.2}
      - {position_mm: [1.9659, 0.7412, 0], speed_mm_s: 0.2}
      - {position_mm: [2.0000, 1.0000, 0], speed_mm_s: 0.2}
      - {position_mm: [1.9659, 1.2588, 0], speed_mm_s: 0.2}
      - {position_mm: [1.8660, 1.5000, 0], speed_mm_s: 0.2}
      - {position_mm: [1.7071, 1.7071, 0], speed_mm_s: 0.2}
      - {position_mm: [1.5000, 1.8660, 0], speed_mm_s: 0.2}
      - {position_mm: [1.2588, 1.9659, 0], speed_mm_s: 0.2}
      - {position_mm: [1.0000, 2.0000, 0], speed_mm_s: 0.2}
      - {position_mm: [0.0000, 2.0000, 0], speed_mm_s: 0.2}
    expect: {cross_track_um: 100}   # mean speed: the reference slows in the rounded corners
