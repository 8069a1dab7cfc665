vehicle:
  name: seed hatch
  mass_kg: 1200
  frontal_area_m2: 2.1
  drag_coefficient: 0.3
  wheel_radius_m: 0.3
battery:
  capacity_kwh: 40
  nominal_voltage_v: 350
  internal_resistance_ohm: 0.1
motor:
  peak_power_kw: 90
  peak_torque_nm: 250
  max_speed_rpm: 12000
