trusted_signers: ["ed25519:00ff", 42]
# A mid-size BEV sedan used by the benchmarks and golden tests. Our own
# round-number parameters, not a real car.
vehicle:
  name: "Bench sedan"
  mass_kg: 1700
  frontal_area_m2: 2.3
  drag_coefficient: 0.27
  wheel_radius_m: 0.33
  primary_reduction_ratio: 9.0
  transmission_efficiency: 0.97
battery:
  model: wasm
  wasm_file: ../../../resources/models/rint_c_battery.wasm
  capacity_kwh: 70
  nominal_voltage_v: 400
  internal_resistance_ohm: 0.07
  soc_init: 0.9
motor:
  peak_power_kw: 150
  peak_torque_nm: 300
  max_speed_rpm: 16000
tyre:
  rolling_resistance_coeff: 0.008
