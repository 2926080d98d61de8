# rolling_n42.yaml — the N42-grade rolling "microrobot" device of seed ch.3 (fig.4, fig.5): a 2.55 mm diameter,
# 3.18 mm long cylinder with an axially magnetised 1.59 mm x 1.59 mm NdFeB cylinder at its geometric centre,
# polarised perpendicular to the device's long axis, rolling on a polystyrene floor in corn syrup (plant.yaml's
# fluid) at 8 mT. Read by the one device-file reader (rotamag::loadDeviceFile); the physics is
# rotamag::device::RollingCylinderModel (docs/physics.md "Rolling cylinders of ch. 3").
type: rolling_cylinder
device_id: rolling_n42

cylinder:
  diameter: 2.55e-3      # [m] seed ch.3
  length: 3.18e-3        # [m] seed ch.3

magnet:
  direction: [0, 0, 1]   # body frame, perpendicular to the cylinder axis x_b (seed ch.3)
  # m = Br V / mu0 = 1.30 T * pi (0.795e-3 m)^2 * 1.59e-3 m / mu0 = 3.266e-3 A m^2 (N42: 1.28-1.32 T)
  remanence: 1.30
  radius: 0.795e-3       # [m]
  length: 1.59e-3        # [m]

# Magnet 3.16 mm^3 of NdFeB (7.5 g/ml) + 13.1 mm^3 shell (assumed 1.2 g/ml: a printed resin; the seed does not
# give it) = 39.4 mg; it displaces 16.2 mm^3 of syrup (22.1 mg), so it rests on the floor with 1.7e-4 N.
mass: 3.94e-5            # [kg]

drag:
  # c of ch.3 eq 3 while rolling: chosen so that the plant's step-out m |B| / c is the seed's 2.75 Hz at 8 mT:
  # c = 3.266e-3 A m^2 * 8e-3 T / (2 pi * 2.75 Hz). The grades alone explain a moment ratio of 1.115; the seed's
  # step-outs differ by 1.41 ("unintended surface irregularities"), so each device carries its own drag.
  rotational_drag: 1.5121e-6   # [N m s]
  # Advance per revolution while synchronous: the seed's fig.5(a) speed at 1 Hz (0.88 mm/s), i.e. rolling with
  # slip (2 pi a = 8.01 mm would be no slip).
  distance_per_revolution: 0.88e-3   # [m]
