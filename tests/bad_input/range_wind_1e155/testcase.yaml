testcase:
  name: "Hurricane of 1e155 m/s"
environment:
  wind_speed_ms: 1e155
route:
  mode: parametric
  distance_km: 0.3
  target_speed_kmh: 40
