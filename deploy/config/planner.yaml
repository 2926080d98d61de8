# Field planner (services/field_planner). SI units.
rate_hz: 50                 # setpoint and status rate
active_device: swimmer1     # the uniform field of a Helmholtz system serves one device at a time
devices:
  - calibration: calibration/swimmer1.yaml
limits:
  max_speed: 2.0e-3         # m/s: faster requests are rejected
  max_acceleration: 1.0e-4  # m/s^2: cap on the commanded velocity's change (seed ch.2 sec.5 (iii))
  step_out_margin: 0.95     # |Omega| <= margin * step-out frequency (seed ch.2 sec.5 (i))
  max_axis_rate: 1.5708     # rad/s: turn rate of the commanded axis x~ (a calibration's max_axis_rate wins)
  workspace_min: [-0.0125, -0.0125, -0.025]  # m: goals and path waypoints outside this box are rejected
  workspace_max: [0.0125, 0.0125, 0.025]     #    (the vial, as localization.yaml's pose gate)
closed_loop:                # position goals and paths on localized poses (rotamag/device/pose)
  kp: 1.0                   # 1/s   proportional gain on the position error (ceiling: see gains)
  ki: 0.3                   # 1/s^2 integral gain (absorbs a wrong viscosity, seed ch.2 sec.4.4)
  gains: device             # device: lower kp, ki and the axis rate to what the calibration's measured axis
                            #   response allows (rotamag calibrate axis-response; docs/physics.md); fixed: as above
  damping: 0.7071           # zeta of the position loop around the device's axis lag (gains: device)
  max_integral_velocity: 4.0e-4   # m/s anti-windup clamp
  default_speed: 2.0e-4     # m/s  along a path when a waypoint gives none
  tolerance: 3.0e-5         # m    a waypoint counts as reached within this distance
  localization_timeout: 0.5 # s    no pose for this long -> stop commanding motion (drive to safe state)
  omega_about_localized_axis: false # true: Omega least-squares about the localized x_h (tried; docs/decisions.md)
  step_on_pose: true        # a new pose triggers a control step at once (else only every 1/rate_hz)
