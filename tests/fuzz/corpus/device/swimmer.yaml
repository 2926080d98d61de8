# swimmer.yaml — the seed's scaled magnetic helical swimmer (seed ch.2 sec.4.2-4.3, fig.5).
# Read by the one device-file reader, rotamag::loadDeviceFile (common/config/rotamag/config/device_file.h), for
# both the plant (loadDeviceSpec) and the localization (loadDeviceGeometry: helix and head); unknown keys are
# rejected by both with the same "file:line: key" error. `type:` is optional (helical_swimmer, the only type so
# far). Fluid-independent: viscosity and density come from plant.yaml. Field magnitude and step-out limits are
# the planner's (planner.yaml), not the device's.
#
# Frame: the helix frame h of seed ch.2 fig.2 — x_h along the helix axis, origin O_h at the helix centre,
# right-handed helix. With a positive rotation about x_h (Omega > 0) the swimmer moves along +x_h.
device_id: swimmer1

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

# rft: every entry of eq 35 from resistive-force theory (eqs 2-38) at the plant's viscosity.
# measured: rft with a11, a22 (sinking with omega = 0) and b11 (hover at 2.23 Hz) replaced by the seed's
#   sec.4.3 measurements, scaled by viscosity/measured.viscosity; rejected if [A B; B^T C] is then not
#   positive definite.
resistance_model: rft
measured:
  a11: 0.42               # [N s/m]
  a22: 4.4                # [N s/m]
  b11: -3.9e-5            # [N s]
  viscosity: 2.5          # [Pa s] corn syrup at room temperature, when they were measured
