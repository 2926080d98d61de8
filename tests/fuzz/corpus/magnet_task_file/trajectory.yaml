placement: trajectory
field_axis: [0, 1, 0]
trajectory:
  - {position: [0, 0, 0.15], speed: 0.01}
  - {position: [0.05, 0, 0.15], speed: 0.01}
spin_rate: 0.5
profile: lateral_law
duration: 3
