# plant.yaml — the plant simulator (services/plant_sim): the simulated physical world.
# Loaded by rotamag::plant::loadPlantConfig; unknown keys are rejected, every error names file, key and reason.
# Paths are relative to this file's folder.

fluid:
  viscosity: 2.5          # eta [Pa s]: corn syrup, ~2500 cP (seed ch.2 sec.4.2)
  density: 1360           # rho [kg/m^3]: 1.36 g/ml (seed ch.2 sec.4.2)

gravity: [0, 0, -9.80665] # [m/s^2], world frame (z up)

# The same coil file the coil-current drive allocates with (omit the key to use the built-in seed Table 1).
coils: coils.yaml

amplifier:                # AMC S16A8 current-mode servo; current and voltage limits come from coils.yaml
  current_loop_bandwidth: 2000   # [Hz] (R + Kp) / (2 pi L)
  peak_time: 2.0                 # [s] at peak current before the i^2 t foldback to the continuous current
  command_timeout: 0             # [s] amplifier-side watchdog: no coil command this long -> 0 A (0 = off, so the
                                 # drive's own watchdog is what acts; docs/drive.md "Amplifier-side watchdog")

# Optional: the field sources the plant sums (default: the coils alone). A rotating_dipole is an actuator magnet
# (seed ch.4) at a fixed pose and spin angle; with `commanded: true` (at most one) it follows
# rotamag/magnet/command from that pose (docs/plant.md "Field, torque and force", "The magnet").
# field_sources:
#   - type: coils
#   - type: rotating_dipole
#     moment: 12.6
#     moment_direction: [0, 0, 1]
#     spin_axis: [1, 0, 0]
#     position: [0, 0, 0.1]
#     commanded: false
#
# Optional: a horizontal floor z = height [m] that rolling devices rest on (the swimmer ignores it).
# floor: {height: 0.0}

# The container: the seed's 25 x 25 x 50 mm vial about the workspace centre (localization.yaml's workspace box). Its
# six faces are walls for every device type (frictionless unilateral contact of each device's hull; the hull is a
# capsule around what the cameras see); without `floor:` its bottom is the floor rolling devices roll on. Omit the
# key for an unbounded fluid. docs/plant.md "Container and contact".
container:
  min: [-0.0125, -0.0125, -0.025]   # [m]
  max: [0.0125, 0.0125, 0.025]      # [m]

# Between devices: dipole-dipole force and torque (magnetic) and hull contact (contact); both on by default.
# interaction: {magnetic: true, contact: true}

devices:
  - file: devices/swimmer.yaml
    initial_position: [0, 0, 0]  # O_h [m]
    initial_axis: [0, 0, 1]      # x_h in world: vertical, head down (the seed's hover configuration)
    initial_roll: 0.0            # [rad] about x_h

integration:
  step: 1.0e-3            # [s] input sampling and output interval (CVODE BDF steps adaptively inside)
  rtol: 1.0e-6
  atol_position: 1.0e-10  # [m]
  atol_quaternion: 1.0e-8
  atol_current: 1.0e-6    # [A]

publish:
  state_rate: 200         # [Hz] rotamag/coil/state and rotamag/device/ground_truth (>= 100 Hz)

# Simulated cameras: the rig file (cameras, calibrations, frame rate, rendering), relative to this file. The
# devices are drawn with the geometry of their device files above (helix and head), so the cameras see the
# swimmer that is simulated. Omit the key for a plant without cameras. docs/plant.md "Cameras".
cameras: cameras.yaml
