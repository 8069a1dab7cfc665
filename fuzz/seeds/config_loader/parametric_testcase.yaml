testcase:
  name: seed cruise
  description: |
    two lines
    of text
environment: &env
  ambient_temp_c: -7
  wind_speed_ms: 3
  wind_angle_deg: 180
route:
  mode: parametric
  distance_km: 2
  target_speed_kmh: 90
  grade_pct: -1.5
payload:
  passengers: 2
simulation:
  dt_s: 0.5
  rate_divisors: {battery: 2, hvac: 4}
charging: {enabled: true, mode: ac, start_s: 10, end_s: 20}
outputs: [*env]
