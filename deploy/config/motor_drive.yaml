# Actuator-motor drive (rotamag-motor-drive): magnet setpoints -> magnet commands. docs/drive.md "Motor drive".
# SI units (m, s, rad, rad/s); every key is optional (defaults as below, except shutdown_ramp_time and the workspace,
# which are wider here than built in: they cover the rigs of deploy/config), unknown keys are errors.
port: sim                  # sim: rotamag/magnet/command to the plant simulator | canopen: CiA 402 spin motor
                           # over SocketCAN + robot arm (section canopen below; docs/drive.md "canopen port")
rate_hz: 1000              # loop rate = rotamag/magnet/command rate
status_rate_hz: 50         # rotamag/magnet/drive_status
watchdog_timeout: 0.08     # [s] no valid setpoint for this long while running -> retract (spinning at retract.spin_rate)
                           # (4 periods of the 50 Hz setpoint stream: the planner's loss acted on within
                           # 100 ms; run with --realtime so a loaded PC does not trip it falsely)
shutdown_ramp_time: 15.0   # [s] SIGINT/SIGTERM: retracted within this; must cover the worst case under the limits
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
  min: [-0.40, -0.40, 0.05]           # the arm's reach over the rigs of deploy/config (the seed's MH5 reaches 0.7 m)
  max: [0.40, 0.40, 0.40]
  device_min: [-0.30, -0.30, -0.05]   # where the devices move (tank floor, the lumens of plant_magnet_*lumen.yaml)
  device_max: [0.30, 0.30, 0.0]
  min_clearance: 0.04

stream:                    # streamed output (docs/drive.md "Streamed output"), with the sim port
  horizon: 0.12            # [s] each command carries this much of the coming motion; 0 = plain commands
  period: 0.004            # [s] sample spacing (a whole number of loop periods)
                           # past the horizon (a stalled drive): keep spinning at the last rate (ch.4 eq 22),
                           # hold the orientation, move to retract.position at <= limits.max_speed per axis

retract:                   # the safe state: go here spinning far above step-out, stop the spin here
  position: [0.0, 0.0, 0.28]
  spin_rate: 125.0         # [rad/s] on the way (ch.4 eq 22: the mean force of a magnet spinning far above the
                           # device's step-out vanishes; a stopped magnet pulls hardest); 0 = brake at once
  rotation_axis: [1, 0, 0] # world spin axis at start

speed_law:                 # speed_law 1 (ch.5 eq 3) without a device position in the setpoint: the direction from
  device_direction: [0, 0, -1]        # the magnet to the device, projected onto the spin plane

canopen:                   # port: canopen only (read and validated always). Fixed PDO mapping: docs/drive.md
  interface: can0          # SocketCAN interface (ip link set can0 up type can bitrate 1000000)
  node_id: 1               # CANopen node of the spin motor's servo drive, 1..127
  mode: csv                # csv: cyclic synchronous velocity (0x6060 = 9) | pv: profile velocity (3)
  configure_pdos: true     # write the fixed PDO mapping by SDO at start (false: the drive already holds it)
  encoder_counts_per_rev: 16384   # 0x6064 position increments per magnet revolution (after any gearing)
  encoder_offset: 0        # 0x6064 counts at spin angle 0 (the dipole along magnet.moment_direction)
  velocity_units_per_count: 1     # 0x60FF / 0x606C units per (count/s)
  following_error_window: 0.5     # [rad] commanded vs measured spin angle ...
  following_error_time: 0.05      # [s] ... beyond the window this long -> fault
  feedback_timeout: 0.02   # [s] no TPDO1 this long -> fault (>= 2 loop periods)
  heartbeat_period: 0.1    # [s] the drive's heartbeat producer time (0x1017)
  heartbeat_timeout: 0.3   # [s] no heartbeat this long -> fault (0 = not monitored)
  enable_timeout: 1.0      # [s] start-up, enable sequence or fault reset must complete within this
  sdo_timeout: 0.05        # [s] per SDO write at start-up
  quick_stop_deceleration: 1000   # [rad/s^2] 0x6085 (>= limits.max_spin_acceleration)
  profile_acceleration: 500       # [rad/s^2] pv only: 0x6083/0x6084 (>= limits.max_spin_acceleration)
  arm: none                # the robot arm: none = fixed mount (the only arm of this build; robot_arm.h)
