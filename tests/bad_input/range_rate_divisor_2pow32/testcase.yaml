testcase:
  name: "Divisor past u32"
route:
  mode: parametric
  distance_km: 0.3
  target_speed_kmh: 40
simulation:
  rate_divisors:
    coolant: 4294967296
