# Field planner for the permanent-magnet rig (seed ch.4-5; docs/magnet.md). `rig: magnet` selects the magnet
# planner (services/field_planner/lib/rotamag/planner/magnet_planner.h); the coil rig's file is planner.yaml.
# Operators send magnet tasks (rotamag magnet ...): placement relative | trajectory | fixed_axis, a field axis or
# a motion (direction or path), a spin rate and profile. SI units; unknown keys are errors.
rig: magnet
rate_hz: 50
active_device: sphere1
plant: plant_magnet.yaml              # the fluid and gravity the device model needs
device: devices/rolling_sphere.yaml   # the active device: its inverse (v -> field axis), moment and drag
localization_timeout: 0.5             # [s] no pose for this long -> the task stops and the drive retracts

magnet:
  moment: 12.6                        # |m_a| [A m^2] (ch.5; ch.4's fit: 12.7)
  box_min: [-0.40, -0.40, 0.05]       # where the magnet centre may go (motor_drive.yaml's workspace; the floor)
  box_max: [0.40, 0.40, 0.40]
  cameras: []                         # camera centres [m]: fixed-axis placement keeps off their lines of sight
  sightline_clearance: 0.025          # [m] magnet radius 12.7 mm + margin
  sync_margin: 0.9                    # constant spin <= 0.9 x ch.4 eq 20 for the device's drag
  state_timeout: 0.2                  # [s] eq 5 uses the measured magnet position when this fresh
  path_end_tolerance: 2.0e-3          # [m]
  path_lookahead: 0.05                # [m] off a path, aim this far ahead on it (steers back onto it; in a lumen
                                      # the wall keeps the device on, and a short lookahead would only tilt w_h)

lateral_search:                       # ch.5 law with its gain searched online (spin profile lateral_search)
  initial_rate: 0.5                   # [rad/s] mean actuator rate to start from
  raise_rate: 0.03                    # [1/s] relative increase while synchronous
  backoff: 0.7                        # rate x this on a detected step-out
  stepout_ratio: 0.5                  # measured / expected speed below this = stepped out
  window: 2.0                         # [s] speed judged over this window
  settle: 3.0                         # [s] after a back-off
