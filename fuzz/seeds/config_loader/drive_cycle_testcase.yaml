testcase:
  name: seed cycle
route:
  mode: drive_cycle
  drive_cycle_file: data/drive_cycles/seed.csv
  repeat: 2
  range_test: false
simulation:
  max_duration_s: 100
  stop_on_soc_min: false
