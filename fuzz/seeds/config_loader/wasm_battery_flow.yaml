vehicle: {name: "flow \"seed\"", mass_kg: 1.5e3, frontal_area_m2: 2, drag_coefficient: 0.25, wheel_radius_m: 0.31}
battery: {model: wasm, wasm_file: models/missing.wasm, params: {r0_ohm: 0.05, cells: 96}, capacity_kwh: 60, nominal_voltage_v: 400, internal_resistance_ohm: 0.07}
motor: {model: efficiency_map, map_file: map.csv, peak_power_kw: 150, peak_torque_nm: 300, max_speed_rpm: 16000}
hvac: {model: cabin_load, deadband_k: 0.5}
road_load: {model: steady_state}
