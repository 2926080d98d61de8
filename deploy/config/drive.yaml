# drive.yaml — coil-current drive (services/coil_drive, docs/drive.md).
# Loaded by rotamag::drive::loadDriveConfig; every key is optional (defaults = the values below), unknown keys
# and out-of-range values are rejected with file:line: key: reason. SI units (T, rad/s, s).

port: sim                 # sim (rotamag/coil/command to the plant simulator) | comedi (DAQ analog output)
rate_hz: 1000             # loop rate (coil commands per second)
status_rate_hz: 50        # rotamag/drive/status rate
state_rate_hz: 200        # rotamag/coil/state rate; published only by a port that measures (comedi.measure)
start_enabled: true       # false: wait for a DriveControl enable before any setpoint is applied

# Issue 12: the loss of the planner makes the coils safe within 100 ms. The 50 Hz setpoint stream allows 4 missed
# periods (0.08 s), then 12 mT ramps to zero in 20 ms. Planner and drive run --realtime (SCHED_FIFO where
# permitted) so an ordinary load does not stall the stream that long (docs/reliability.md "Fault matrix").
watchdog_timeout: 0.08    # s   no valid setpoint for this long while running -> ramp to zero and hold
ramp_down_rate: 0.6       # T/s watchdog / disable / setpoint-disable ramp (12 mT in 20 ms)
shutdown_ramp_time: 0.2   # s   SIGINT/SIGTERM: ramp to zero within this time, then zeros

# Smoothness of the synthesised field (seed ch.2 sec.5 (iii): no rapid steering changes).
max_axis_rate: 1.5707963  # rad/s  axis turns along the great circle at most this fast (pi/2)
max_omega_accel: 377.0    # rad/s^2 (0 -> 30 Hz in 0.5 s)
max_magnitude_rate: 0.02  # T/s    |B| slew towards a target (soft start)
max_phase_rate: 3.1415927 # rad/s  extra rotation that applies a phase reference
# Axis hold (docs/decisions.md, "Field through zero rotation"): below |Omega| = below_omega a static-ish field
# would leave a helical swimmer free to turn about the field direction; the field then swings back and forth
# in its plane (amplitude a (1 - |Omega|/below_omega), at swing_frequency), which pins the helix axis to x~
# while the mean rotation, and so the propulsion, stays Omega. below_omega: 0 turns it off.
axis_hold:
  below_omega: 2.0        # rad/s
  swing_amplitude: 0.6    # rad   (34 deg)
  swing_frequency: 2.0    # Hz

# Setpoints outside these are rejected (the allocator may grant less, never more).
max_omega: 188.4955592    # rad/s  (2 pi 30 Hz)
max_field: 0.012          # T
allocation_margin: 0.98   # fraction of the current / voltage limits (coils.yaml) the allocator may use

# Streamed output (docs/drive.md "Streamed output"): with the sim port every coil command carries the next
# `horizon` of samples at rate_hz, which the simulated amplifiers play on their own, so a drive stall shorter than
# the horizon changes nothing; past it every channel ramps linearly to 0 A over safe_ramp_time and the amplifiers
# flag it (CoilState.fault_flags bit3). horizon 0 = plain commands (held by the amplifiers). The comedi port
# writes single samples (the Sensoray 626 has no analog-output command support; docs/drive.md).
stream:
  horizon: 0.12           # s  (120 samples at 1 kHz; at most 255 loop periods)
  safe_ramp_time: 0.02    # s

comedi:                   # used when port: comedi (the seed's Sensoray 626 + three AMC S16A8, seed ch.2 sec.4.1)
  device: /dev/comedi0
  subdevice: -1           # -1: first analog-output subdevice
  channels: [0, 1, 2]     # DAQ channel of coil channel x (inner), y (middle), z (outer)
  range: 0                # range index; -1: find the range covering voltage_range (comedi_find_range)
  voltage_range: [-10.0, 10.0]  # V, used when range is -1
  volts_per_amp: [1.25, 1.25, 1.25]  # V/A command gain of each amplifier (here 10 V = 8 A); calibrate per drive
  offset_volts: [0.0, 0.0, 0.0]      # V output at 0 A (trim of each amplifier's input offset)
  measure:                # read-back of the amplifiers' current monitors (analog input); off by default.
    enabled: false        # true: the drive publishes the measured currents on rotamag/coil/state
    subdevice: -1         # -1: first analog-input subdevice
    channels: [0, 1, 2]   # AI channel of coil channel x, y, z
    range: 0              # range index; -1: find the range covering voltage_range
    voltage_range: [-10.0, 10.0]  # V, used when range is -1
    aref: ground          # ground | common | diff (how the monitor outputs are wired)
    amps_per_volt: [0.8, 0.8, 0.8]  # A/V current-monitor gain of each amplifier: calibrate (check the datasheet)
    offset_volts: [0.0, 0.0, 0.0]   # V monitor output at 0 A
    settle_ns: 0          # > 0: wait this long after switching the multiplexer (comedi_data_read_delayed)
