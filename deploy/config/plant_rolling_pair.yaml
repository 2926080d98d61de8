# plant_rolling_pair.yaml — the plant of seed ch.3 fig.4-5: the N42 and N52 rolling devices side by side on a
# polystyrene floor in corn syrup, driven by the Helmholtz coils (8 mT in the seed). Loaded by
# rotamag::plant::loadPlantConfig (docs/plant.md "Several devices"); unknown keys are rejected.
# Paths are relative to this file's folder.

fluid:
  viscosity: 2.5          # eta [Pa s]: corn syrup, 2500 cps (seed ch.3)
  density: 1360           # rho [kg/m^3]: 1.36 g/ml (seed ch.3)

gravity: [0, 0, -9.80665] # [m/s^2], world frame (z up)

coils: coils.yaml

# The dish: a 60 x 60 mm polystyrene floor at z = 0 (the square paths of fig.5 are 3-9 mm), 20 mm of syrup. Its
# bottom is the floor the devices roll on (with slip, their device files); the other faces are walls.
container:
  min: [-0.030, -0.030, 0.0]   # [m]
  max: [0.030, 0.030, 0.020]   # [m]

# Dipole-dipole force and torque between the devices and contact between their hulls (both on by default). At
# 10 mm the neighbour's field is ~0.36 mT (4.5 % of the applied 8 mT) and the force up to ~0.36 mN, twice a
# device's weight on the floor; at 3 mm ~13 mT.
interaction:
  magnetic: true
  contact: true

# Side by side, 10 mm apart across their rolling direction: axes along y, so a field rotating about +y rolls both
# along +x. The centres rest at the cylinder radius above the floor.
devices:
  - file: devices/rolling_n42.yaml
    initial_position: [0.0, -0.005, 1.275e-3]
    initial_axis: [0, 1, 0]
  - file: devices/rolling_n52.yaml
    initial_position: [0.0, 0.005, 1.275e-3]
    initial_axis: [0, 1, 0]

integration:
  step: 1.0e-3
  rtol: 1.0e-6
  atol_position: 1.0e-10
  atol_quaternion: 1.0e-8
  atol_current: 1.0e-6

publish:
  state_rate: 200
