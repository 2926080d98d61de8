placement: fixed_axis
actuator_axis: [0, 0, 1]
distance: 0.15
path: [[0, 0, 0], [0.02, 0, 0], [0.04, 0.01, 0]]
spin_rate: 1.0
profile: lateral_search
allow_step_out: true
