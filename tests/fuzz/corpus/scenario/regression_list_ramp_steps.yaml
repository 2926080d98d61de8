# Seed ch.2 sec.4.4 experiments, flown by the bench (format: docs/bench.md), first in open loop (velocity
# commands, as in the seed), then in closed loop (position goals followed on localized poses).
#   fig.6  hover -> ramp to 0.35 mm/s horizontal -> hold -> back to hover (the operator stepped 0.05 mm/s)
#   fig.7  0.1 mm/s at 30 deg above and 30 deg below the horizontal
#   fig.8  U-turn at constant forward speed
# Open loop: velocities in m/s (SI). Closed loop: path waypoints in mm relative to the device's localized
# position at the segment start, speeds in mm/s.
# Between the open-loop figures, and before the closed-loop part, a `recentre` segment flies the device back
# in closed loop (like an operator steering it back into the middle of the view) to a point given relative to
# where the scenario started: each figure then starts from a known place, and the drift of one open-loop
# figure (with --viscosity-scale 1.15 the gravity compensation overshoots and the device climbs ~0.05 mm/s
# while hovering; with 0.85 it sinks and fig.6 flies ~15 % further) is not carried into the next one, out of
# the cameras' view (cameras/*.yaml: about +/-9.9 mm across, +/-7.4 mm high about the vial centre; the swimmer
# reaches 2.7 mm from O_h, so O_h is lost below about -4.7 mm). fig.7a and 7b start at the start point (at 0.85
# the device sinks 1.9 mm during 7a and 2.5 mm during 7b with its hovers), fig.8 1 mm above it; fig.6 (9.5 mm along +x) starts 5 mm to
# -x of it; the closed-loop part (x from its start to 9.6 mm to -x) starts 4.8 mm to +x. `figure` pairs the
# open- and closed-loop rows in the table; recentre segments are not in it.
# Re-centring is at 0.2 mm/s, not faster (history, docs/bench.md; the descent cap it once needed is gone since
# the planner reverses the spin through Omega = 0, issue 8): the open-loop drift is mostly vertical, so a
# re-centre is often a descent, and a descent near the free-sinking speed (d11 W = 0.43 mm/s in the planner's model; 0.37 mm/s in
# a fluid 15 % thicker) needs Omega -> 0, beyond it the axis flipped by 180 deg (seed ch.2 sec.3, "modulo
# 180 deg"; sec.5 (ii)/(iii): no rapid pitch changes). At 0.35 mm/s straight down plus the feedback's
# correction the planner crossed it, the swimmer turned over, and the ~1 mm error it left, corrected at the
# planner's acceleration cap, grew into an oscillation that spoilt the whole closed-loop part. Each duration
# lets the worst case (1.15 or 0.85) arrive and settle, so the next segment starts from rest at the target.
# Closed-loop bounds are the issue's: hold within 50 um, cross-track < 0.1 mm, steady speed within 3 %.
# The planner caps the commanded acceleration (planner.yaml limits.max_acceleration, 1e-4 m/s^2): every ramp
# here is slower than that cap, so what is commanded is what is flown; its path follower's reference obeys the
# same cap, so a closed-loop path gets `margin` (default 5 s) beyond its length / speed.
# `expect` bounds are coarse on purpose: they catch a broken chain (wrong sign, wrong axis, no gravity
# compensation), not model error; the seed itself measured 22-75 % errors in fig.7 (ch.2 sec.4.4).
name: ch2 figs 6-8, open and closed loop
description: "hover, 0.1 mm/s at +/-30 deg (fig.7), U-turn at 0.2 mm/s (fig.8), 0.35 mm/s horizontal (fig.6); then the same with position feedback, and a 3 mm square"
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
    duration: 10
    velocity: [0, 0, 0]

  # fig.7a / 7b (towards -x)
  - name: 0.1 mm/s at +30 deg
    figure: fig.7 +30 deg
    duration: 15
    velocity: {speed: 0.1e-3, elevation_deg: 30, azimuth_deg: 180}
    ramp: 1.5
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: hover after +30 deg
    duration: 8
    velocity: [0, 0, 0]
    ramp: 1.5
  - name: re-centre before -30 deg
    recentre: {position_mm: [0, 0, 0], speed_mm_s: 0.2}
    duration: 32      # 1.15: 2.8 mm, 2.5 of them down (0.11 mm/s); 0.85: 2.2 mm up; + ramps and settling

  - name: 0.1 mm/s at -30 deg
    figure: fig.7 -30 deg
    duration: 15
    velocity: {speed: 0.1e-3, elevation_deg: -30, azimuth_deg: 180}
    ramp: 1.5
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: hover after -30 deg
    duration: 8
    velocity: [0, 0, 0]
    ramp: 1.5

  - name: re-centre after fig.7
    recentre: {position_mm: [0, 0, 1], speed_mm_s: 0.2}
    duration: 30      # 1.15: 2.6 mm, level; 0.85: 4.4 mm, 3.5 up; + ramps and ~6 s to settle. 1 mm up: fig.8
                      # sinks 3.2 mm at 0.85 (climbs 2.5 at 1.15)

  # fig.8 (out along -x, back along +x)
  - name: 0.2 mm/s along -x
    figure: fig.8 U-turn
    duration: 10
    velocity: {speed: 0.2e-3, elevation_deg: 0, azimuth_deg: 180}
    ramp: 3
  - name: U-turn
    figure: fig.8 U-turn
    duration: 15
    velocity: {speed: 0.2e-3, elevation_deg: 0, azimuth_deg: 180}
    turn: {to_azimuth_deg: 0}     # clockwise seen from above (through +y), constant speed
  - name: 0.2 mm/s along +x
    figure: fig.8 U-turn
    duration: 10
    velocity: {speed: 0.2e-3, elevation_deg: 0, azimuth_deg: 0}
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: hover after fig.8
    duration: 10
    velocity: [0, 0, 0]
    ramp: 3

  - name: re-centre before fig.6
    recentre: {position_mm: [-5, 0, 1], speed_mm_s: 0.2}
    duration: 44      # up to ~7 mm (5.6 along -x, 1.9 across from the U-turn, 2.2 up or 3.5 down). 1 mm up:
                      # at 0.85 fig.6 and its hover sink ~4.5 mm, and the hovering swimmer's head must stay
                      # inside the view (a cut view gives no pose, docs/vision.md); at 1.15 it climbs ~2.4 mm

  # fig.6 (along +x)
  - name: accelerate to 0.35 mm/s
    duration: 7
    velocity: {speed: 0.35e-3, elevation_deg: 0, azimuth_deg: 0}
    ramp: 7
    ramp_steps: [1, 2]
  - name: hold 0.35 mm/s horizontal
    figure: fig.6 0.35 mm/s
    duration: 20
    velocity: {speed: 0.35e-3, elevation_deg: 0, azimuth_deg: 0}
    expect: {speed_error: 0.35, direction_error_deg: 20}
  - name: decelerate to hover
    duration: 7
    velocity: [0, 0, 0]
    ramp: 7
    ramp_steps: 7
  - name: hover after fig.6
    duration: 10
    velocity: [0, 0, 0]

  - name: re-centre before the closed loop
    recentre: {position_mm: [4.8, 0, 0], speed_mm_s: 0.2}
    duration: 34      # 2.5 mm down at 0.1 mm/s (1.15) or 3.4 mm up (0.85); settled before the hold starts

  # ---- closed loop: the same figures as position goals (mm, mm/s, relative to the segment start) ----------
  - name: hold position
    figure: hover
    duration: 10
    hold: true
    expect: {hold_error_um: 50}

  # fig.6: 7 mm along -x at 0.35 mm/s (20 s at speed, like the open-loop hold)
  - name: path 0.35 mm/s horizontal
    figure: fig.6 0.35 mm/s
    path:
      - {position_mm: [-7, 0, 0], speed_mm_s: 0.35}
    expect: {cross_track_um: 100, speed_error: 0.03}

  # fig.7: 1.5 mm at 0.1 mm/s, 30 deg above then 30 deg below the horizontal (towards -x)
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

  # fig.8: 2 mm along +x, a half circle of radius 1 mm counter-clockwise seen from above (12 chords), 2 mm along -x
  - name: path U-turn 0.2 mm/s
    figure: fig.8 U-turn
    path:
      - {position_mm: [2.0000, 0.0000, 0], speed_mm_s: 0.2}
      - {position_mm: [2.2588, 0.0341, 0], speed_mm_s: 0.2}
      - {position_mm: [2.5000, 0.1340, 0], speed_mm_s: 0.2}
      - {position_mm: [2.7071, 0.2929, 0], speed_mm_s: 0.2}
      - {position_mm: [2.8660, 0.5000, 0], speed_mm_s: 0.2}
      - {position_mm: [2.9659, 0.7412, 0], speed_mm_s: 0.2}
      - {position_mm: [3.0000, 1.0000, 0], speed_mm_s: 0.2}
      - {position_mm: [2.9659, 1.2588, 0], speed_mm_s: 0.2}
      - {position_mm: [2.8660, 1.5000, 0], speed_mm_s: 0.2}
      - {position_mm: [2.7071, 1.7071, 0], speed_mm_s: 0.2}
      - {position_mm: [2.5000, 1.8660, 0], speed_mm_s: 0.2}
      - {position_mm: [2.2588, 1.9659, 0], speed_mm_s: 0.2}
      - {position_mm: [2.0000, 2.0000, 0], speed_mm_s: 0.2}
      - {position_mm: [0.0000, 2.0000, 0], speed_mm_s: 0.2}
    expect: {cross_track_um: 100}   # mean speed: the reference slows in the rounded corners

  # a 3 mm square in the horizontal plane at 0.2 mm/s (clockwise seen from above), back to its start. The last
  # and first 0.25 mm of each side at 0.1 mm/s: the follower rounds a corner within the acceleration cap, which
  # at 0.2 mm/s cuts it by ~70 um (lead v^2/(sqrt2 a) = 0.28 mm); at 0.1 mm/s by ~18 um.
  - name: path 3 mm square 0.2 mm/s
    figure: square 3 mm
    path:
      - {position_mm: [2.75, 0, 0], speed_mm_s: 0.2}
      - {position_mm: [3, 0, 0], speed_mm_s: 0.1}
      - {position_mm: [3, -0.25, 0], speed_mm_s: 0.1}
      - {position_mm: [3, -2.75, 0], speed_mm_s: 0.2}
      - {position_mm: [3, -3, 0], speed_mm_s: 0.1}
      - {position_mm: [2.75, -3, 0], speed_mm_s: 0.1}
      - {position_mm: [0.25, -3, 0], speed_mm_s: 0.2}
      - {position_mm: [0, -3, 0], speed_mm_s: 0.1}
      - {position_mm: [0, -2.75, 0], speed_mm_s: 0.1}
      - {position_mm: [0, 0, 0], speed_mm_s: 0.2}
    expect: {cross_track_um: 100}
