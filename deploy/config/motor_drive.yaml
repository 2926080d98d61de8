# Actuator-motor drive (rotamag-motor-drive): magnet setpoints -> magnet commands. docs/drive.md "Motor drive".
# SI units (m, s, rad, rad/s); every key is optional (defaults as below), unknown keys are errors.
port: sim                  # sim: rotamag/magnet/command to the plant simulator (the only port so far)
rate_hz: 1000              # loop rate = rotamag/magnet/command rate
status_rate_hz: 50         # rotamag/magnet/drive_status
watchdog_timeout: 0.5      # [s] no valid setpoint for this long while running -> spin to zero and retract
shutdown_ramp_time: 8.0    # [s] SIGINT/SIGTERM: retracted within this; must cover the worst case under the limits
start_enabled: true

magnet:                    # the magnet in its holder (holder frame); must match the plant's rotating_dipole
  spin_axis: [1, 0, 0]     # the spin motor turns the magnet about this axis
  moment_direction: [0, 0, 1]  # dipole direction at spin angle 0

limits:
  max_spin_rate: 125.66    # [rad/s] 20 Hz; setpoints above are rejected
  max_spin_acceleration: 500  # [rad/s^2] (ch.5's law at the seed's K_hat = 3, 1.23 Hz, needs 375)
  max_speed: 0.05          # [m/s] magnet centre
  max_acceleration: 0.2    # [m/s^2]
  max_axis_rate: 1.0       # [rad/s] turn of the rotation axis

workspace:                 # the magnet centre stays inside min..max and min_clearance away from the device box
  min: [-0.15, -0.15, 0.05]
  max: [0.15, 0.15, 0.30]
  device_min: [-0.10, -0.10, -0.05]   # where the device moves (the tank)
  device_max: [0.10, 0.10, 0.0]
  min_clearance: 0.04

retract:                   # the safe state: no spin, here (a stopped magnet pulls hardest)
  position: [0.0, 0.0, 0.28]
  rotation_axis: [1, 0, 0] # world spin axis at start

speed_law:                 # speed_law 1 (ch.5 eq 3): direction from the magnet to the device, projected onto the
  device_direction: [0, 0, -1]        # spin plane (MagnetSetpoint carries no device position)
