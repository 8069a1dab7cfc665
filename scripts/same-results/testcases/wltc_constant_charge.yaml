# WLTC with the legacy constant-power charging window part way through.
testcase:
  name: WLTC with a constant-power charge window
route:
  mode: drive_cycle
  drive_cycle_file: ../../../resources/drive_cycles/wltc_class3b.csv
simulation:
  dt_s: 0.1
  external_charging_power_kw: 7
  external_charging_start_s: 300
  external_charging_end_s: 900
