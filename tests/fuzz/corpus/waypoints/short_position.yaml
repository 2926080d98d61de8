waypoints:
  - {position: [0, 0]}
