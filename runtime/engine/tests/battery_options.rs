//! The native packs' opt-in options (issue 12) against closed forms: the
//! terminal voltage window, tables over (temperature, SoC) and the power
//! tables, each stated as the battery's limits so the engine's
//! limits-before-demand path cuts regen and traction by them.

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_engine::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// No aux loads: the battery's demand is the powertrain's alone.
const CAR: &str = "vehicle:\n  name: t\n  mass_kg: 1500\n  frontal_area_m2: 2.0\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\n  primary_reduction_ratio: 9\nbattery:\n  model: rint\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 0.9\nmotor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\naux_loads:\n  headlights_w: 0\n  adas_w: 0\n  infotainment_w: 0\n  power_steering_w: 0\n  other_w: 0\n";
const WLTC: &str = "route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/wltc_class3b.csv\n";

fn vehicle(battery_extra: &str, model: &str) -> VehicleConfig {
    let text = CAR.replace("  model: rint\n", &format!("  model: {model}\n{battery_extra}"));
    parse_vehicle(text.as_bytes(), "car.yaml", &root(), &Filesystem { packaged: None }).unwrap_or_else(|e| panic!("{e}"))
}

fn run(v: &VehicleConfig) -> RunResult {
    let t = parse_testcase(format!("testcase:\n  name: t\n{WLTC}").as_bytes(), "t.yaml", &root().join("resources/testcases"), &Filesystem { packaged: None }).unwrap();
    Simulation::new(v, &t, &NativeSlots).unwrap().run(Recorder::in_memory(), &mut |_, _| {}).unwrap_or_else(|e| panic!("{e}"))
}

fn extremes(r: &RunResult, f: impl Fn(&vehron_core::Bus) -> f64) -> (f64, f64) {
    r.rows.iter().map(|row| f(&row.bus)).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)))
}

#[test]
fn a_voltage_ceiling_caps_charge_at_the_closed_form_current() {
    // Just above each pack's OCV at SoC 0.9: 400 V for the rint, ~430.1 V for the ECM.
    for (model, v_max) in [("rint", 402.0), ("ecm_2rc", 430.8)] {
        let free = run(&vehicle("", model));
        let capped = run(&vehicle(&format!("  max_voltage_v: {v_max}\n"), model));
        let (v_free, v_capped) = (extremes(&free, |b| b.v_batt_v).1, extremes(&capped, |b| b.v_batt_v).1);
        assert!(v_free > v_max + 0.5, "{model}: regen lifts the free pack past {v_max} V ({v_free})");
        assert!(v_capped <= v_max + 1e-9, "{model}: the terminal voltage stays at or below {v_max} V ({v_capped})");
        assert!(capped.ledger.regen_limited_j > 0.0 && free.ledger.regen_limited_j == 0.0, "{model}: the cap is stated and cuts regen before it is asked");
        let [road, dc] = capped.ledger.balance_residuals();
        assert!(road < 1e-9 && dc < 1e-9, "{model}: the books close");
    }
    // The rint's OCV is 400 V, so 402 V allows (402 − 400) / 0.05 = 40 A:
    // at most 402 · 40 = 16 080 W of charge.
    let capped = run(&vehicle("  max_voltage_v: 402\n", "rint"));
    let (i_min, _) = extremes(&capped, |b| b.i_batt_a);
    assert!((-40.0 - 1e-9..-39.0).contains(&i_min), "{i_min}");
}

#[test]
fn a_voltage_floor_caps_discharge_and_a_cell_window_is_the_pack_window() {
    // 400 V OCV down to 396 V over 0.05 ohm: at most 80 A, 396 · 80 W.
    let floor = run(&vehicle("  min_voltage_v: 396\n", "rint"));
    let (_, i_max) = extremes(&floor, |b| b.i_batt_a);
    assert!(i_max <= 80.0 + 1e-9 && i_max > 79.0, "{i_max}");
    assert!(floor.ledger.traction_limited_j > 0.0);
    let cells = run(&vehicle("  cells_in_series: 100\n  min_cell_voltage_v: 3.96\n", "rint"));
    assert_eq!(cells.ledger, floor.ledger, "100 cells × 3.96 V is the 396 V pack floor");
}

/// A table over `axes` (YAML flow text) with `values`.
fn table(name: &str, axes: &str, values: &str) -> String {
    format!("  params:\n    {name}:\n      axes: [{axes}]\n      values: {values}\n")
}

const SOC: &str = "{ name: soc, unit: \"1\", points: [0.0, 1.0] }";
const TEMP_SOC: &str = "{ name: temperature, unit: K, points: [250.0, 320.0] }, { name: soc, unit: \"1\", points: [0.0, 1.0] }";

#[test]
fn tables_that_restate_the_scalars_give_the_scalar_runs_bit_for_bit() {
    let rint = run(&vehicle("", "rint"));
    let flat_r0 = run(&vehicle(&table("r0_table_ohm", TEMP_SOC, "[[0.05, 0.05], [0.05, 0.05]]"), "rint"));
    assert_eq!(flat_r0.ledger, rint.ledger);
    let flat_ocv = run(&vehicle(&table("ocv_table_v", SOC, "[400.0, 400.0]"), "rint"));
    assert_eq!(flat_ocv.ledger, rint.ledger);
    let ecm = run(&vehicle("", "ecm_2rc"));
    let flat_c1 = run(&vehicle(&table("c1_table_f", TEMP_SOC, "[[8000.0, 8000.0], [8000.0, 8000.0]]"), "ecm_2rc"));
    assert_eq!(flat_c1.ledger, ecm.ledger);
}

#[test]
fn a_linear_ocv_table_sets_the_charge_basis_and_the_ocv() {
    // OCV 360 V at SoC 0 to 440 V at SoC 1: mean 400 V, as the rint's
    // nominal voltage, so the basis is unchanged; the OCV follows the SoC.
    let v = vehicle(&table("ocv_table_v", SOC, "[360.0, 440.0]"), "rint");
    assert_eq!(v.battery.capacity_ah, 150.0);
    let r = run(&v);
    for row in r.rows.iter().step_by(997) {
        assert!((row.bus.v_ocv_v - (360.0 + 80.0 * row.bus.soc)).abs() < 80.0 * 1e-3, "{} V at SoC {}", row.bus.v_ocv_v, row.bus.soc);
    }
    // A table over 0.2..1 is held at 380 V below SoC 0.2: mean 0.2·380 + 0.8·(380 + 440)/2.
    let held = vehicle(&table("ocv_table_v", "{ name: soc, unit: \"1\", points: [0.2, 1.0] }", "[380.0, 440.0]"), "ecm_2rc");
    assert!((held.battery.capacity_ah - 60_000.0 / (0.2 * 380.0 + 0.8 * 410.0)).abs() < 1e-9, "{}", held.battery.capacity_ah);
}

#[test]
fn an_r0_table_is_read_at_the_pack_temperature() {
    // With no heat source the pack stays at the run's 25 °C (298.15 K),
    // where the table over 250..320 K reads 0.05 + (320 − 298.15) / 70 ·
    // 0.05 ohm: the run is the scalar run at that resistance.
    let r_cold = 0.05 + (320.0 - 298.15) / 70.0 * 0.05;
    let still = "thermal:\n  battery_loss_w_per_a: 0\n";
    let parse = |text: String| parse_vehicle(text.as_bytes(), "car.yaml", &root(), &Filesystem { packaged: None }).unwrap();
    let table =
        parse(CAR.replace("  soc_init: 0.9\n", "  soc_init: 0.9\n  params:\n    r0_table_ohm: { axes: [{ name: temperature, unit: K, points: [250.0, 320.0] }], values: [0.1, 0.05] }\n") + still);
    let scalar = parse(CAR.replace("internal_resistance_ohm: 0.05", &format!("internal_resistance_ohm: {r_cold}")) + still);
    let (a, b) = (run(&table), run(&scalar));
    assert!((a.last.t_batt_k - a.initial.t_batt_k).abs() < 1e-9, "the pack stays at ambient");
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    assert!(rel(a.ledger.battery_loss_j, b.ledger.battery_loss_j) < 1e-9, "{} vs {}", a.ledger.battery_loss_j, b.ledger.battery_loss_j);
    assert!(rel(a.last.soc, b.last.soc) < 1e-12);
    assert!(a.ledger.battery_loss_j > 1.25 * run(&vehicle("", "rint")).ledger.battery_loss_j, "the cold pack loses more");
}

#[test]
fn power_tables_are_stated_as_limits_and_cut_regen_and_traction() {
    let limited = run(&vehicle(
        "  params:\n    max_charge_power_table_w: { axes: [{ name: soc, unit: \"1\", points: [0.0, 1.0] }], values: [5000.0, 5000.0] }\n    max_discharge_power_table_w: { axes: [{ name: soc, unit: \"1\", points: [0.0, 1.0] }], values: [20000.0, 20000.0] }\n",
        "ecm_2rc",
    ));
    let (p_min, p_max) = extremes(&limited, |b| b.p_batt_w);
    assert!((-5000.0 * (1.0 + 1e-9)..-4990.0).contains(&p_min), "{p_min}");
    assert!(p_max <= 20_000.0 * (1.0 + 1e-9) && p_max > 19_990.0, "{p_max}");
    assert!(limited.ledger.regen_limited_j > 0.0 && limited.ledger.traction_limited_j > 0.0);
    let [road, dc] = limited.ledger.balance_residuals();
    assert!(road < 1e-9 && dc < 1e-9);
}

fn lumped(model: &str, battery_extra: &str, thermal: &str) -> VehicleConfig {
    let text = CAR.replace("  model: rint\n", &format!("  model: {model}\n{battery_extra}")) + "thermal:\n  battery_model: lumped\n" + thermal;
    parse_vehicle(text.as_bytes(), "car.yaml", &root(), &Filesystem { packaged: None }).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_lumped_pack_without_links_keeps_the_booked_loss_as_heat() {
    // Adiabatic: ΔT = ∫ Q dt / C with Q the pack's stated loss (I²R for the
    // rint, I²R + polarisation for the ECM). The heat lags the books by
    // less than one battery window (0.5 s of 1800 s), hence 1e-3.
    for model in ["rint", "ecm_2rc"] {
        let r = run(&lumped(model, "  thermal_mass_kjk: 50\n", "  battery_coolant_ua_w_per_k: 0\n"));
        let rise_k = r.last.t_batt_k - r.initial.t_batt_k;
        let expected_k = r.ledger.battery_loss_j / 50e3;
        assert!(expected_k > 0.5, "{model}: a visible rise ({expected_k} K)");
        assert!((rise_k - expected_k).abs() < 1e-3 * expected_k, "{model}: {rise_k} K vs {expected_k} K");
    }
}

#[test]
fn a_lumped_pack_settles_toward_its_sinks_and_leaves_the_energy_alone() {
    let trend = run(&vehicle("", "rint"));
    let linked = run(&lumped("rint", "  thermal_mass_kjk: 50\n", "  battery_coolant_ua_w_per_k: 0\n  battery_ambient_ua_w_per_k: 30\n"));
    let adiabatic = run(&lumped("rint", "  thermal_mass_kjk: 50\n", "  battery_coolant_ua_w_per_k: 0\n"));
    let amb = trend.initial.t_ambient_k;
    let (rise_linked, rise_adiabatic) = (linked.last.t_batt_k - amb, adiabatic.last.t_batt_k - amb);
    assert!(rise_linked > 0.0 && rise_linked < rise_adiabatic, "{rise_linked} vs {rise_adiabatic}");
    // No temperature feeds back into the energy books of a table-free pack.
    assert_eq!(linked.ledger, trend.ledger);
}

#[test]
fn a_pack_heater_holds_its_threshold_and_books_what_it_drew() {
    // Adiabatic 50 kJ/K pack at 25 °C, a 2 kW heater below 40 °C: 0.04 K/s
    // until 40 °C (about 375 s), then on only below it. Its heat is its DC
    // draw, so C·ΔT = conditioning + internal loss.
    let r = run(&lumped("rint", "  thermal_mass_kjk: 50\n", "  battery_coolant_ua_w_per_k: 0\n  battery_heater_w: 2000\n  battery_heat_below_c: 40\n"));
    let stored_j = 50e3 * (r.last.t_batt_k - r.initial.t_batt_k);
    let l = &r.ledger;
    assert!(l.battery_conditioning_j > 2000.0 * 300.0, "{}", l.battery_conditioning_j);
    assert!((stored_j - (l.battery_conditioning_j + l.battery_loss_j)).abs() < 1e-3 * stored_j, "{stored_j} J vs {} + {}", l.battery_conditioning_j, l.battery_loss_j);
    // Past 40 °C only the pack's own loss warms it (no link to cool it).
    assert!(r.last.t_batt_k > 313.15 - 0.1 && l.battery_conditioning_j < 0.5 * 2000.0 * 1800.0, "{} K", r.last.t_batt_k);
    // The heater's draw is a DC load: in the net, and the books close.
    let plain = run(&vehicle("", "rint"));
    assert!((l.net_j() - plain.ledger.net_j() - l.battery_conditioning_j).abs() < 1e-6 * l.net_j());
    let [road, dc] = l.balance_residuals();
    assert!(road < 1e-9 && dc < 1e-9, "{road:e} {dc:e}");
}

#[test]
fn a_pack_cooler_draws_its_heat_over_its_cop() {
    // Above 20 °C the 3 kW cooler runs from the first window: 3000 / 2.5 W.
    let r = run(&lumped("rint", "  thermal_mass_kjk: 500\n", "  battery_coolant_ua_w_per_k: 0\n  battery_cooler_w: 3000\n  battery_cool_above_c: 20\n"));
    let removed_j = 500e3 * (r.initial.t_batt_k - r.last.t_batt_k) + r.ledger.battery_loss_j;
    assert!((r.ledger.battery_conditioning_j - removed_j / 2.5).abs() < 1e-3 * r.ledger.battery_conditioning_j, "{} vs {}", r.ledger.battery_conditioning_j, removed_j / 2.5);
}

#[test]
fn current_tables_lower_the_c_rate_limits() {
    // 40 A charge everywhere; discharge 100 A above SoC 0.5 (the run stays there; the free peak is ~130 A).
    let tables = "  params:\n    max_charge_current_table_a: { axes: [{ name: soc, unit: \"1\", points: [0.0, 1.0] }], values: [40.0, 40.0] }\n    max_discharge_current_table_a: { axes: [{ name: soc, unit: \"1\", points: [0.0, 0.5, 1.0] }], values: [20.0, 100.0, 100.0] }\n";
    for model in ["rint", "ecm_2rc"] {
        let r = run(&vehicle(tables, model));
        let (i_min, i_max) = extremes(&r, |b| b.i_batt_a);
        assert!((-40.0 - 1e-9..-39.0).contains(&i_min), "{model}: {i_min}");
        assert!(i_max <= 100.0 + 1e-9 && i_max > 99.0, "{model}: {i_max}");
        assert!(r.ledger.regen_limited_j > 0.0 && r.ledger.traction_limited_j > 0.0, "{model}");
        let [road, dc] = r.ledger.balance_residuals();
        assert!(road < 1e-9 && dc < 1e-9, "{model}");
    }
}
