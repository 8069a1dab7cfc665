# WLTC on a 4 % grade into a headwind, stopped by distance, with rate
# divisors that share no factor (the schedule, the grade and trig path,
# the distance stop).
testcase:
  name: Graded WLTC, odd divisors, distance stop
environment:
  ambient_temp_c: 31.0
  wind_speed_ms: 4.0
route:
  mode: drive_cycle
  drive_cycle_file: ../../../resources/drive_cycles/wltc_class3b.csv
  grade_pct: 4.0
  distance_km: 12
simulation:
  dt_s: 0.05
  rate_divisors: {battery: 3, hvac: 7, aux: 2, thermal: 11, coolant: 13}
