# rolling_sphere.yaml — the spherical rolling device of seed ch.4 (fig.4(c)): a sphere around a 6.35 mm cube
# grade-N52 NdFeB magnet at its centre, rolled on a floor by the rotating field of the actuator magnet.
# Read by the one device-file reader (rotamag::loadDeviceFile); the physics is rotamag::device::RollingSphereModel
# (docs/physics.md "Rolling sphere"). Fluid (viscosity, density) and the floor come from plant.yaml.
# The seed gives the magnet, not the sphere: radius and density below are assumptions (a 12.7 mm sphere).
type: rolling_sphere
device_id: sphere1

sphere:
  radius: 6.35e-3        # r [m] (assumed: a 1/2-inch sphere around the 6.35 mm cube)

magnet:
  direction: [0, 0, 1]   # dipole in the body frame (any direction: the sphere is isotropic)
  # 6.35 mm cube, N52 (Br ~ 1.45 T): m = Br V / mu0 = 1.45 T (6.35e-3 m)^3 / mu0 = 0.296 A m^2
  moment: 0.296

# Mean density of the whole sphere (magnet 1.9 g + printed shell ~0.8 g over 1.07 cm^3) [kg/m^3] (assumed);
# or give `mass:` [kg] instead.
density: 2500

# Stokes drag 6 pi eta r and 8 pi eta r^3 times these factors. 1 = unbounded fluid; a sphere touching the floor
# has more (Goldman-Cox-Brenner: both grow as ln(r/gap) with the gap set by roughness): calibrate them from a
# measured rolling speed or step-out rate. Optional.
drag:
  translation_factor: 1.0
  rotation_factor: 1.0
