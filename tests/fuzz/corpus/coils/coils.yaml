# coils.yaml — triaxial nested Helmholtz coil system (seed ch.2 sec.4.1, Table 1).
# Loaded by rotamag::loadCoilConfig (common/config/rotamag/config/coil_config.h); every key below except
# `calibration` and `center` is required, and unknown keys are rejected.
#
# Radius and turns are per individual coil; resistance and inductance are per series-connected pair.
# All coils are 14 AWG magnet wire; the separation of the coils in a pair equals their radius.
pairs:            # exactly three, in channel order x, y, z
  - name: inner
    axis: [1, 0, 0]        # normalised on load
    radius: 0.044          # m
    separation: 0.044      # m
    turns_per_coil: 63     # 9 wide x 7 deep
    resistance: 0.5        # ohm, pair
    inductance: 0.944e-3   # H, pair
  - name: middle
    axis: [0, 1, 0]
    radius: 0.069          # m
    separation: 0.069      # m
    turns_per_coil: 99     # 11 wide x 9 deep
    resistance: 0.9        # ohm, pair
    inductance: 3.78e-3    # H, pair
  - name: outer
    axis: [0, 0, 1]
    radius: 0.098          # m
    separation: 0.098      # m
    turns_per_coil: 143    # 13 wide x 11 deep
    resistance: 1.6        # ohm, pair
    inductance: 12.2e-3    # H, pair

calibration:              # optional: field per ampere at the centre, T/A; rows = field x,y,z; columns = channel
  source: model           # "model" (computed from pairs) or "measured" (then give matrix: [[...],[...],[...]])
  # The seed calibrated with a Hirst GM08 gaussmeter at the workspace centre; a measured matrix looks like
  #   source: measured
  #   matrix: [[1.287e-3, 0, 0], [0, 1.290e-3, 0], [0, 0, 1.312e-3]]

amplifiers:               # one entry for all channels, or a list of three
  # Advanced Motion Controls S16A8 per pair, one PS2x300W supply (seed ch.2 sec.4.1).
  continuous_current: 8.0 # A   (allocation limit on the current amplitude)
  peak_current: 16.0      # A   (trip level)
  supply_voltage: 48.0    # V
  voltage_headroom: 2.0   # V   kept free for the amplifier's own current loop; usable = supply - headroom
