# plant_magnet_lumen.yaml — the threaded capsule of seed ch.4 fig.4(d) in the straight 22.2 mm PVC lumen of fig.6,
# driven by the actuator magnet in the radial position of fig.6(a). Same keys as plant.yaml (docs/plant.md).
# Frame (seed fig.6): the lumen runs along world y; p = device position relative to the magnet's centre.
# In fig.6(a) p = [0, 0, -125] mm: the magnet is 125 mm above the capsule's centre, spinning about w_a || y. In the
# radial position the field turns about w_h = -w_a (ch.4 sec.III-A), so a positive spin rate about +y gives
# w_h = [0, -1, 0] and the right-handed capsule travels towards -y (right to left, as in fig.6(a)).

fluid:
  viscosity: 2.5          # the plant's fluid; the capsule's lumen is dry (its friction is the wall's)
  density: 1360

gravity: [0, 0, -9.80665]

coils: coils.yaml         # integrated (the coil drive still sees its coils) but not a field source here

field_sources:
  - type: rotating_dipole
    moment: 12.7                  # |m_a| [A m^2]: the seed's ch.4 fit (25.4 mm N42 cylinder)
    moment_direction: [0, 0, 1]   # holder frame, as motor_drive.yaml's magnet: (the drive commands this holder)
    spin_axis: [1, 0, 0]          # holder frame; normal to the moment (ch.4 m_a^T w_a = 0)
    position: [0, 0, 0.1239]      # 125 mm above the capsule's centre (which rests 1.1 mm below the centreline)
    orientation: [0.70710678, 0, 0, 0.70710678]   # world_R_holder (w, x, y, z): the spin axis along world y
                                                   # (fig.6(a)) until the first command
    commanded: true               # follow rotamag/magnet/command (fig.6: 5 rad/s)

lumen:
  bore_diameter: 22.2e-3          # seed ch.4 sec.III
  polyline: [[0, 0.15, 0], [0, -0.15, 0]]   # 300 mm straight along y, centreline at z = 0, drawn in the direction
                                            # of travel (from +y to -y)

devices:
  - file: devices/threaded_capsule.yaml
    initial_position: [0, 0, -1.1e-3]   # centre [m]: resting on the bottom of the bore (11.1 - 10.0 mm)
    initial_axis: [0, 1, 0]             # x_b along the lumen (the dipole, body z, points up towards the magnet)

integration:
  step: 1.0e-3
  rtol: 1.0e-6
  atol_position: 1.0e-10
  atol_quaternion: 1.0e-8
  atol_current: 1.0e-6

publish:
  state_rate: 200
  magnet_state_rate: 200
