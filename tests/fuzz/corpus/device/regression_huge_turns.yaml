# swimmer_half.yaml — the RFT seed swimmer (devices/swimmer.yaml) with EVERY LENGTH HALVED: helix radius, pitch,
# filament radius, head radius, head offset, magnet radius and length. Same number of turns (3.5) and pitch angle
# (tan(theta) = 2 pi r_h / pitch = 2.64, theta = 69.2 deg), same materials: mass and volume scale by 1/8, and so do
# the magnet's moment (Br V / mu0) and the weight. A member of the swimmer family (docs/physics.md).
# Read by rotamag::loadDeviceFile (common/config/rotamag/config/device_file.h) for the plant and the localization;
# unknown keys are rejected. Fluid-independent: viscosity and density come from plant.yaml.
#
# Scaling at fixed fluid (RFT, every length x 1/2; ln(0.18 Lambda / a) is scale-free): A ~ L -> 1/2,
# B ~ L^2 -> 1/4, C ~ L^3 -> 1/8; d11, d22 x 2; e11 x 1/2; W x 1/8; free-sinking speeds d W x 1/4; hover
# Omega = d11 W / e11 x 1/2; step-out m |B| / c_eff unchanged (both ~ L^3).
#
# Frame: the helix frame h of seed ch.2 fig.2 — x_h along the helix axis, origin O_h at the helix centre,
# right-handed helix. With a positive rotation about x_h (Omega > 0) the swimmer moves along +x_h.
device_id: swimmer_half

helix:
  turns: 99999999999999
  radius: 210e-6          # r_h [m] = 420e-6 / 2
  pitch: 0.5e-3           # [m] = 1e-3 / 2 (theta = 69.2 deg, unchanged)
  filament_radius: 0.05e-3 # [m] = 0.1e-3 / 2

head:
  radius: 0.2363e-3       # r_m [m] = 0.4726e-3 / 2 (sphere of the halved magnet's volume)
  offset: -1.125e-3       # k [m] = -2.25e-3 / 2: at the rear, behind the 1.75 mm helix (half-length 0.875 mm)

magnet:
  direction: [0, 0, 1]    # dipole in the helix frame: perpendicular to the helix axis (as swimmer.yaml)
  # m = Br V / mu0 = 1.43 T * pi (0.1875e-3 m)^2 * 0.5e-3 m / mu0 = 6.28e-5 A m^2 (1/8 of swimmer.yaml's 5.03e-4)
  remanence: 1.43         # Br [T] (N50, unchanged)
  radius: 0.1875e-3       # [m] = 0.375e-3 / 2
  length: 0.5e-3          # [m] = 1.0e-3 / 2

mass: 1.1125e-6           # [kg] = 8.9e-6 / 8
volume: 1.6375e-10        # [m^3] = 1.31e-9 / 8 (buoyancy)
center_of_mass_offset: 0.0   # [m] (0 stays 0 when halved)

resistance_model: rft     # RFT at the plant viscosity (the seed's measurements are for the full-size swimmer)
