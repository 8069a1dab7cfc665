testcase:
  name: ok
route:
  mode: drive_cycle
  drive_cycle_file: "data/\ttab.csv"
