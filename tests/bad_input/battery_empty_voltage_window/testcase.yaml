testcase:
  name: "Short parametric"
route:
  mode: parametric
  distance_km: 0.3
  target_speed_kmh: 40
simulation:
  dt_s: 0.1
