# plant_magnet_curved_lumen.yaml — the spherical device of seed ch.4 fig.4(c) in a curved 22.2 mm lumen (fig.8), the
# actuator magnet's spin axis fixed at w_a = [-0.71, 0, 0.71] (fig.8(a)) and |p| = 150 mm. Same keys as plant.yaml
# (docs/plant.md); the planner moves the magnet (eq 13) to keep the field axis at the sphere perpendicular to the
# lumen. The seed gives neither the lumen's shape nor its size: a horizontal quarter circle of 200 mm centreline
# radius (314 mm long) is assumed, starting along +y at the origin and turning towards -x.

fluid:
  viscosity: 2.5          # the plant's fluid (the sphere's Stokes drag, docs/physics.md "Rolling sphere")
  density: 1360

gravity: [0, 0, -9.80665]

coils: coils.yaml         # integrated (the coil drive still sees its coils) but not a field source here

field_sources:
  - type: rotating_dipole
    moment: 12.7                  # |m_a| [A m^2] (ch.4 fit)
    moment_direction: [0, 0, 1]   # holder frame, as motor_drive.yaml's magnet: (the drive commands this holder)
    spin_axis: {a: 1}
    # Start pose from ch.4 eqs 7-13: rolling along +y on the bottom of the bore needs w_h = z x y = [-1, 0, 0];
    # rho = w_h . w_a = 0.707, gamma = 0.872, +p^ = [-0.872, 0, 0.490] (magnet below the floor), so p = -150 mm +p^
    # and the magnet sits at the sphere's centre - p (above it, towards -x).
    position: [-0.1307892, 0, 0.0686951]
    orientation: [0.27059805, -0.27059805, -0.65328148, -0.65328148]   # world_R_holder: spin axis x -> w_a
                                  # = [-0.71, 0, 0.71], the moment at spin angle 0 (z) -> +y
    commanded: true

lumen:
  bore_diameter: 22.2e-3
  arc:
    centre: [-0.2, 0, 0]          # centreline x(phi) = centre + radius (cos phi u + sin phi (n x u))
    radius: 0.2                   # [m] (assumed)
    normal: [0, 0, 1]             # horizontal arc, turning right-handedly about +z
    start_direction: [1, 0, 0]    # u: the start point is the origin, the start tangent n x u = +y
    sweep: 1.5707963              # a quarter circle [rad] (assumed)

devices:
  - file: devices/rolling_sphere.yaml
    initial_position: [0, 0, -4.75e-3]   # centre [m]: on the bottom of the bore (11.1 - 6.35 mm)
    initial_axis: [1, 0, 0]
    initial_roll: 1.5707963              # body z (the dipole) to -y: along the field of the magnet at spin angle 0
                                         # (m_a = +y), so the sphere does not first roll a quarter turn backwards

integration:
  step: 1.0e-3
  rtol: 1.0e-6
  atol_position: 1.0e-10
  atol_quaternion: 1.0e-8
  atol_current: 1.0e-6

publish:
  state_rate: 200
  magnet_state_rate: 200
