# swimmer_measured.yaml — the seed swimmer (geometry, magnet, mass, volume exactly as devices/swimmer.yaml) with the
# seed's MEASURED resistance (ch.2 sec.4.3) instead of RFT: the default reading of the seed's hover, 2.23 rad/s.
# Read by rotamag::loadDeviceFile (common/config) for the plant and the localization; unknown keys are rejected.
# The other reading: swimmer_measured_hz.yaml.
#
# The seed's hover: "the rotational speed necessary to balance the gravitational force was found to be 2.23 Hz
# making b11 = -3.9e-5 N s" (ch.2 sec.4.3). With eq 35 at v = 0 the hover speed is Omega = |f|/|b11| (the
# planner's d11 W / e11 with e11 = -b11/a11), |f| = 8.7e-5 N (the seed's gross weight, m g, 8.9 mg). Which unit
# the 2.23 is in is the "2.23 Hz question" (docs/decisions.md, docs/physics.md sec.8).
#
# Default reading: 2.23 rad/s (as the seed computed it: -8.7e-5 N / 2.23 = -3.9e-5 N s, the printed b11; the
# project uses rad/s, docs/decisions.md). Planner numbers: d11 = 2.38, d22 = 0.227 m/(N s), e11 = 9.29e-5 m.
# In the plant it hovers (net weight 6.98e-5 N with buoyancy) at 1.79 rad/s; see docs/decisions.md for how well the
# axis holds (test tests/unit/plant/test_measured_readings.cpp).
device_id: swimmer_measured

helix:
  turns: 3.5              # n
  radius: 420e-6          # r_h [m]: mean radius of the 1.0 mm OD / 0.68 mm ID Nitinol tube wall
  pitch: 1e-3             # axial advance per turn [m]; tan(theta) = 2 pi r_h / pitch  (theta = 69.2 deg)
  filament_radius: 0.1e-3 # [m] equivalent round filament of the 0.2 mm x 0.16 mm ribbon (docs/plant.md)

head:
  # The 1 mm long, 0.75 mm diameter NdFeB cylinder as the sphere of equal volume, (3/4 0.375^2 1)^(1/3) mm
  # = 0.4726 mm (aspect ratio 1.33, near isometric; seed sec.5 (iv): Stokes drag is insensitive to small
  # changes of shape). Same value as docs/physics.md sec.7.
  radius: 0.4726e-3       # r_m [m]
  # Centre of the head along x_h from O_h: the helix is 3.5 mm long, the magnet sits behind it:
  # -(1.75e-3 + 0.5e-3) m. Negative = at the rear (swimming is along +x_h).
  offset: -2.25e-3        # k [m]

magnet:
  direction: [0, 0, 1]    # dipole in the helix frame: perpendicular to the helix axis (seed sec.4.2)
  # Axially magnetised N50 cylinder: m = Br V / mu0 = 1.43 T * pi (0.375e-3 m)^2 * 1e-3 m / mu0 = 5.03e-4 A m^2
  remanence: 1.43         # Br [T] (N50: 1.40-1.46 T)
  radius: 0.375e-3        # [m]
  length: 1.0e-3          # [m]

mass: 8.9e-6              # [kg], measured (seed sec.4.3: weight 8.7e-5 N)
# Displaced volume [m^3] for buoyancy, estimated (docs/plant.md): Nitinol helix ribbon 9.88 mm x 0.2 mm x
# 0.16 mm = 0.32 mm^3, the 1.5 mm tube section with its magnet pocket ~0.55 mm^3, the magnet 0.44 mm^3
# -> 1.31 mm^3. Check: 0.87 mm^3 Nitinol (6.45 g/ml) + 0.44 mm^3 NdFeB (7.5 g/ml) = 8.9 mg, the measured mass.
volume: 1.31e-9
center_of_mass_offset: 0.0   # [m] along x_h from O_h, where the net weight acts

# measured: the RFT matrix of the geometry above with a11, a22 (sinking with omega = 0) and b11 (hover) replaced by
# the seed's sec.4.3 measurements, scaled by viscosity/measured.viscosity; rejected if [A B; B^T C] is then not
# positive definite (docs/plant.md, "Choosing resistance_model: measured").
resistance_model: measured
measured:
  a11: 0.42               # [N s/m] seed sec.4.3, vertical sinking with a static field (omega = 0)
  a22: 4.4                # [N s/m] seed sec.4.3, horizontal sinking
  # b11 = -|f| / Omega_hover = -8.7e-5 N / 2.23 rad/s (the seed prints -3.9e-5) [N s]
  b11: -3.901e-5
  viscosity: 2.5          # [Pa s] corn syrup at room temperature, when they were measured
