testcase:
  name: "A trace at 1e200 km/h"
route:
  mode: drive_cycle
  drive_cycle_file: cycle.csv
