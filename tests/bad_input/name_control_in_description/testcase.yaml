testcase:
  name: ok
  description: "line one\nline two \x1b[5m blink"
route:
  mode: parametric
  distance_km: 1
  target_speed_kmh: 50
