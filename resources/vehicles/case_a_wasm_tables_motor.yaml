# Case A (see case_a_compact_fastback_84kwh.yaml for every source and
# estimate) with all three slots served by vehron:models@0.2.0 components
# shipped in resources/models/: the Rust two-RC ECM pack with its OCV and R0
# given as tables (guest-models/rust-ecm-battery, 0.2.0 build), the Rust heat
# pump (guest-models/rust-heat-pump-hvac, 0.2.0 build) and the Rust traction
# motor (guest-models/rust-motor), the native analytical motor's twin.
#
# The R0 grid is the CSV next to this file, case_a_r0_table.csv.
#
# Tables (our own estimates, not measured data):
#   ocv_table_v: a typical NMC cell OCV curve (3.30 V empty, 3.72 V at half
#     charge, 4.18 V full; the usual steep knee below 10 % and the flat
#     middle) times 192 cells in series (697 V / 3.63 V nominal per cell).
#   r0_table_ohm (case_a_r0_table.csv): 0.100 ohm at 25 degC and mid SoC (the
#     pack's internal_resistance_ohm), times a temperature factor (3.0 at
#     -20 degC, 2.2 at -10, 1.6 at 0, 1.25 at 10, 1.0 at 25, 0.9 at 40: the
#     Arrhenius-like rise of electrolyte and charge-transfer resistance in
#     the cold) and a SoC factor (1.3 empty, 1.1 at 20 %, 1.0 mid, 1.05 full).
#
vehicle:
  name: "Compact fastback, 84 kWh, wasm table ECM + heat pump + motor"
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
  model: wasm
  wasm_file: ../models/ecm_2rc_battery_v0_2.wasm
  params:
    c1_f: 9000
    report_heat: 1
    ocv_table_v:
      axes:
        - { name: soc, unit: "1", points: [0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0] }
      values: [633.6, 662.4, 677.8, 691.2, 698.9, 706.6, 714.2, 727.7, 741.1, 756.5, 775.7, 802.6]
    r0_table_ohm: { csv: case_a_r0_table.csv }
  capacity_kwh: 84.0
  nominal_voltage_v: 697.0
  internal_resistance_ohm: 0.1
  soc_init: 0.95
  soc_min: 0.05
  soc_max: 0.98

motor:
  model: wasm
  wasm_file: ../models/traction_motor.wasm
  params:                     # the traction motor guest's efficiency constants
    base_efficiency: 0.93
    min_efficiency: 0.70
    max_efficiency: 0.98
    regen_efficiency: 0.854
  regen_efficiency: 0.854      # also the engine's regen path (reducer x motor x inverter)
  peak_power_kw: 168.0
  peak_torque_nm: 350.0
  max_speed_rpm: 16000.0
  inverter_efficiency: 0.985
  max_regen_power_kw: 75.6
  regen_blend_factor: 0.8761   # calibrated (see case_a_compact_fastback_84kwh.yaml)

tyre:
  model: rolling_resistance
  rolling_resistance_coeff: 0.0065
  tyre_size: "225/55 R18"

hvac:
  model: wasm
  wasm_file: ../models/heat_pump_hvac_v0_2.wasm
  params:
    rated_power_kw: 5.0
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
