# Case A with a thermally derated motor and regen routed through the
# components (motor slot channels, the components regen path).
vehicle:
  name: "Compact fastback sedan, 84 kWh RWD (IONIQ 6 LR-like)"
  archetype: compact_fastback_sedan
  powertrain: bev
  mass_kg: 1925.0           # kerb (DIN, no driver)
  payload_kg: 0.0             # the testcase adds driver and test-mass allowance
  frontal_area_m2: 2.192
  drag_coefficient: 0.21
  wheel_radius_m: 0.342
  primary_reduction_ratio: 10.65
  secondary_reduction_ratio: 1.0
  transmission_efficiency: 0.985
  drivetrain_efficiency: 1.0

battery:
  model: rint
  capacity_kwh: 84.0
  nominal_voltage_v: 697.0
  internal_resistance_ohm: 0.1
  soc_init: 0.95
  soc_min: 0.05
  soc_max: 0.98

motor:
  model: analytical
  peak_power_kw: 168.0
  peak_torque_nm: 350.0
  max_speed_rpm: 16000.0
  base_efficiency: 0.93
  min_efficiency: 0.70
  max_efficiency: 0.98
  inverter_efficiency: 0.985
  max_regen_power_kw: 75.6
  regen_efficiency: 0.854
  regen_blend_factor: 0.8761
  continuous_power_kw: 40.0
  derate_start_c: 24.0
  derate_end_c: 40.0
  regen_path: components

tyre:
  model: rolling_resistance
  rolling_resistance_coeff: 0.0065
  tyre_size: "225/55 R18"

hvac:
  model: cabin_load
  rated_power_kw: 5.0
  cop_cooling: 2.5
  cop_heating: 2.0
  cabin_setpoint_c: 22.0

aux_loads:
  headlights_w: 0.0
  adas_w: 60.0
  infotainment_w: 60.0
  power_steering_w: 80.0
  other_w: 0.0
