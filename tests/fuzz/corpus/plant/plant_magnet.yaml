# plant_magnet.yaml — the permanent-magnet bench of seed ch.4: an actuator magnet carried by a robot arm, spun by a
# motor, rolling the spherical device of ch.4 fig.4(c) on a floor. The magnet follows rotamag/magnet/command (the
# actuator-motor drive) and its state is published on rotamag/magnet/state. Same keys as plant.yaml
# (docs/plant.md); the stereo cameras of cameras_magnet.yaml (docs/vision.md "The magnet rig").

fluid:
  viscosity: 2.5          # eta [Pa s] (the plant's corn syrup; seed ch.4 does not give its fluid)
  density: 1360           # rho [kg/m^3]

gravity: [0, 0, -9.80665]

coils: coils.yaml         # integrated (the coil drive still sees its coils) but not a field source here

field_sources:
  - type: rotating_dipole
    moment: 12.6                  # |m_a| [A m^2]: 25.4 mm N42 cylinder (ch.4 fit 12.7, ch.5 12.6)
    moment_direction: [0, 0, 1]   # diametrically magnetised: normal to the spin axis (ch.4 m_a^T w_a = 0)
    spin_axis: [1, 0, 0]          # magnet (holder) frame
    position: [0, 0, 0.15635]     # start: 15 cm above the sphere's centre (radial position, ch.4 fig.1).
                                  # There B = 0.37..0.75 mT: the sphere's rolling step-out m|B|/c_roll is
                                  # 3.9 rad/s at the weakest field, and ch.4 eq 20 allows a constant 1.96 rad/s.
    orientation: [1, 0, 0, 0]     # world_R_magnet (w, x, y, z)
    commanded: true               # follow rotamag/magnet/command

floor: {height: 0.0}              # the sphere rests and rolls on z = 0

devices:
  - file: devices/rolling_sphere.yaml
    initial_position: [0, 0, 6.35e-3]   # centre [m]: resting on the floor
    initial_axis: [1, 0, 0]             # body x in world (the dipole is body z: up, along the field below the magnet)

# Simulated cameras: the magnet rig's stereo pair (seed ch.4 sec.III), relative to this file.
cameras: cameras_magnet.yaml

integration:
  step: 1.0e-3
  rtol: 1.0e-6
  atol_position: 1.0e-10
  atol_quaternion: 1.0e-8
  atol_current: 1.0e-6

publish:
  state_rate: 200           # [Hz] coil state and ground truth
  magnet_state_rate: 200    # [Hz] rotamag/magnet/state (>= 100 Hz)
