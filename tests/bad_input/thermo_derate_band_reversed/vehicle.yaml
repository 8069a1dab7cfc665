vehicle:
  name: car
  mass_kg: 1500
  frontal_area_m2: 2.2
  drag_coefficient: 0.28
  wheel_radius_m: 0.32
  primary_reduction_ratio: 9
battery:
  capacity_kwh: 60
  nominal_voltage_v: 400
  internal_resistance_ohm: 0.05
motor:
  peak_power_kw: 150
  peak_torque_nm: 300
  max_speed_rpm: 15000
  continuous_power_kw: 75
  derate_start_c: 150
  derate_end_c: 110
