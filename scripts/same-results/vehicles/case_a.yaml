# Compact fastback sedan, 84 kWh RWD (IONIQ 6 LR-like)
#
# A reference vehicle assembled from public specification data and the
# VEHRON paper's estimation method. It resembles the named production car in
# its key physical parameters; it is not that car and not an OEM model.
# Reference cycle: WLTC class 3b (resources/testcases/wltc_class3b.yaml)
# Calibration target: 13.50 kWh/100 km (published WLTP).
# Paper (VEHRON v0.2.2) result for this case: 13.21 kWh/100 km at beta 0.83.
#
# Public specification values and where they come from:
#   Cd 0.21; width 1880 mm, height 1495 mm: Hyundai launch material, reported e.g. at
#     https://orbitcontent.com/it/cruisenote/content/20250325492815 and
#     https://www.carsales.com.au/editorial/details/hyundai-ioniq-6-to-bring-614km-range-137766/
#   length 4925 mm (2025 facelift), 168 kW / 350 N·m RWD, 84 kWh, kerb 1925-1987 kg,
#     WLTP 13.5 kWh/100 km: figures given in the task brief for the 2025 IONIQ 6 Long
#     Range RWD (Hyundai 2025 spec sheet, paper ref. hyundai2025ioniq6); not re-checked here.
#   18-inch wheels, 225/55 R18 (the long-range 18-inch variant that carries the best
#     WLTP figure): https://carbuzz.com/news/hyundai-ioniq-6-can-cover-nearly-400-miles-on-a-single-charge
#   top speed 185 km/h: Hyundai spec (brief/paper source; not re-checked).
#
# Estimates (paper methodology unless noted) and their reasons:
#   frontal area = width x height x k_f = 1.88 x 1.495 x 0.78 = 2.192 m2 (k_f 0.78: streamlined fastback)
#   Crr 0.0065: low-rolling-resistance EV tyre on 18-inch wheels (LRR class)
#   wheel radius 0.342 m: tyre 225/55 R18 unloaded diameter 704.7 mm, x 0.97 for the loaded dynamic radius
#   reduction ratio 10.65: e-GMP rear drive unit single reduction, widely published as 10.65:1 (not an OEM brochure figure: estimate); 185 km/h -> 15281 rpm at the motor
#   max_speed_rpm 16000: estimate, above the top-speed motor speed
#   transmission_efficiency 0.985: helical single-speed reducer
#   base_efficiency 0.93: PMSM single rear motor
#   inverter_efficiency 0.985: 800 V e-GMP drive, SiC-capable class
#   drivetrain_efficiency 1.0: losses are carried by transmission, motor and inverter (no double count)
#   nominal_voltage_v 697 and internal_resistance_ohm 0.1: pack-architecture estimates, not published
#   regen_efficiency 0.854: regen path = reducer x motor generating x inverter
#     = 0.985 x (0.93 - 0.05) x 0.985; 0.05 is the analytical model's drop below
#     base efficiency at the light torque of WLTC/MIDC decelerations (~0.25 T_pk, ~0.3 w_max).
#     (The engine default 0.70 is VEHRON's fixed constant; with it β would have to exceed 1
#     for A and D, i.e. it under-represents a modern regen path.)
#   max_regen_power_kw 75.6: 0.45 x peak power (the engine default, written out)
#   regen_blend_factor (beta) = 0.8761: CALIBRATED, not a hardware value; it is the share of
#     wheel braking energy the strategy routes to the motor on this cycle, solved so the
#     simulated kWh/100 km meets the target (runtime/engine/src/calibrate.rs; docs/validation.md)
#   aux loads 200 W in total (no headlights, as in type approval): ~100 Wh over the 1800 s WLTC
#   HVAC: the engine's cabin model, 5 kW thermal, COP 2.5 cooling / 2.0 heating, 22 degC
#     set-point, other cabin constants at engine defaults; at 23 degC it trims ~1 K of cooling:
#     ~53 Wh over the 1800 s WLTC (as in the paper's budgets); ~85 Wh over MIDC at 25 degC
#   thermal constants: engine defaults (they do not enter the energy books)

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
  regen_blend_factor: 0.8761   # calibrated (see header)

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
