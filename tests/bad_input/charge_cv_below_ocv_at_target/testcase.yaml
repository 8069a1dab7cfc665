testcase:
  name: Parked charge to 95 %
route:
  mode: parametric
  target_speed_kmh: 0
  distance_km: 1
simulation:
  dt_s: 1
  max_duration_s: 3600
charging:
  enabled: true
  mode: ac
  start_s: 0
  end_s: 3600
  target_soc: 0.95
