testcase:
  name: "Thin air, twice"
environment:
  ambient_temp_c: 10
  air_density_kg_m3: 1.1
  pressure_kpa: 80
route:
  mode: parametric
  distance_km: 0.3
  target_speed_kmh: 40
