waypoints:
  - {position: [0.0, 0.0, 0.005], speed: 0.001}
  - {position: [0.005, 0.0, 0.005]}
  - {position: [0.005, 0.005, 0.005], speed: 0.0005}
