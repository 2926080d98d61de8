device_id: [swimmer1]
d11: 1
d22: 1
e11: 1
weight: heavy
step_out_frequency: 1
field_magnitude: 0.005
