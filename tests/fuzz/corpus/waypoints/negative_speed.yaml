waypoints:
  - {position: [0, 0, 0], speed: -1}
