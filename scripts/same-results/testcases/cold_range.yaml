# Cold repeated WLTC to the SoC floor (the SoC stop, heater on).
testcase:
  name: Cold WLTC range
environment:
  ambient_temp_c: -10.0
route:
  mode: drive_cycle
  drive_cycle_file: ../../../resources/drive_cycles/wltc_class3b.csv
  range_test: true
simulation:
  dt_s: 0.5
