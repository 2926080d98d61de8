placement: relative
offset: [0, 0, -0.1]
spinrate: 1
