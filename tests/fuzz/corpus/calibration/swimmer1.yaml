# Device calibration for the field planner (seed ch.2 sec.4.3; d = A^-1, e11 = -b11/a11, eq 40-41).
# computed from the plant model deploy/config/plant.yaml
device_id: swimmer1
d11: 6.176078971        # m/(N s)
d22: 6.840943799        # m/(N s)
e11: 4.319399902e-05        # m (propulsion per radian)
weight: 6.980765736e-05     # N, net of buoyancy
gravity_direction: [0, 0, -1]
step_out_frequency: 166.3540557   # rad/s
field_magnitude: 0.008     # T
source: model (deploy/config/plant.yaml, rotamag calibrate model --field 0.008)
