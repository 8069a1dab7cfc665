testcase:
  name: Tiny steps
route:
  mode: parametric
  target_speed_kmh: 50
  distance_km: 100
simulation:
  dt_s: 0.0001
  max_duration_s: 7200
