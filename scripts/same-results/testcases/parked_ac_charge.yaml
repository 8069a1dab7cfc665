# Parked on AC from the start (the charger stage, the charge accounts).
testcase:
  name: Parked AC charge
route:
  mode: parametric
  target_speed_kmh: 0
  distance_km: 1
simulation:
  dt_s: 1
  max_duration_s: 1800
charging:
  enabled: true
  mode: ac
  start_s: 0
  end_s: 1800
  target_soc: 0.97
