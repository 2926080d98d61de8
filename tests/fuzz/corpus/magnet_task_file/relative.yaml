device_id: sphere1
placement: relative
offset: [0, 0, -0.125]
direction: [1, 0, 0]
spin_rate: 1.2
