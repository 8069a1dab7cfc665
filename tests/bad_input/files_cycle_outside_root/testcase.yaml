testcase:
  name: t
route:
  mode: drive_cycle
  drive_cycle_file: ../cycle_bad_header/cycle.csv
