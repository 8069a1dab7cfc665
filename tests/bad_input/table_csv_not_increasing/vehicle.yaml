vehicle:
  name: "Table car"
  mass_kg: 1700
  frontal_area_m2: 2.3
  drag_coefficient: 0.27
  wheel_radius_m: 0.33
  primary_reduction_ratio: 9.0
battery:
  model: rint
  capacity_kwh: 70
  nominal_voltage_v: 400
  internal_resistance_ohm: 0.07
  params:
    r0_ohm: { csv: r0.csv }
motor:
  peak_power_kw: 150
  peak_torque_nm: 300
  max_speed_rpm: 16000
