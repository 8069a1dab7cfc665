//! Limits before demand, model heat and broken promises (issue 10): the
//! battery states what it can deliver and accept, the engine bounds the
//! loads by it before asking, and a model that then delivers something
//! else within those limits stops the run. The packs here wrap the
//! native Rint and change one thing each.

use std::path::{Path, PathBuf};
use vehron_config::*;
use vehron_core::slots::SlotLoadError;
use vehron_core::*;
use vehron_engine::plan::native_battery;
use vehron_engine::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// No aux loads, so the battery's demand is the powertrain's alone.
const CAR: &str = "vehicle:\n  name: t\n  mass_kg: 1500\n  frontal_area_m2: 2.0\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\n  primary_reduction_ratio: 9\nbattery:\n  model: rint\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 0.9\nmotor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\naux_loads:\n  headlights_w: 0\n  adas_w: 0\n  infotainment_w: 0\n  power_steering_w: 0\n  other_w: 0\n";
const WLTC: &str = "route:\n  mode: drive_cycle\n  drive_cycle_file: ../drive_cycles/wltc_class3b.csv\n";

fn vehicle(text: &str) -> VehicleConfig {
    parse_vehicle(text.as_bytes(), "car.yaml", &root(), &Filesystem { packaged: None }).unwrap()
}

fn testcase(body: &str) -> TestcaseConfig {
    parse_testcase(format!("testcase:\n  name: t\n{body}").as_bytes(), "t.yaml", &root().join("resources/testcases"), &Filesystem { packaged: None }).unwrap()
}

/// What the wrapped pack changes.
#[derive(Clone, Copy)]
enum Twist {
    /// States these limits (W) instead of its own, from the start.
    Limits { discharge_w: f64, charge_w: f64 },
    /// Serves only half of every demand, within its own limits.
    HalfDelivery,
    /// States this heat generation, W.
    Heat(f64),
}

struct Twisted {
    inner: Box<dyn BatteryModel>,
    twist: Twist,
}

impl Twisted {
    fn adjust(&self, mut o: BatteryOutput) -> BatteryOutput {
        match self.twist {
            Twist::Limits { discharge_w, charge_w } => {
                o.max_discharge_power_w = discharge_w;
                o.max_charge_power_w = charge_w;
            }
            Twist::HalfDelivery => {}
            Twist::Heat(q) => o.heat_w = Some(q),
        }
        o
    }
}

impl BatteryModel for Twisted {
    fn info(&self) -> &ModelInfo {
        self.inner.info()
    }
    fn initial(&self) -> BatteryOutput {
        self.adjust(self.inner.initial())
    }
    fn step(&mut self, input: &BatteryInput, channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        let mut input = *input;
        if matches!(self.twist, Twist::HalfDelivery) {
            input.power_demand_w *= 0.5;
        }
        let out = self.inner.step(&input, channels)?;
        Ok(self.adjust(out))
    }
}

/// An HVAC that draws nothing, so only traction and regen reach the bus.
struct Off(ModelInfo);

impl HvacModel for Off {
    fn info(&self) -> &ModelInfo {
        &self.0
    }
    fn step(&mut self, input: &HvacInput, _channels: &mut [f64]) -> Result<HvacOutput, SlotError> {
        Ok(HvacOutput { electrical_power_w: 0.0, thermal_power_w: 0.0, cabin_temp_k: input.cabin_temp_k })
    }
}

struct Slots(Twist);

impl SlotFactory for Slots {
    fn battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError> {
        Ok(Box::new(Twisted { inner: native_battery(v, setup).unwrap(), twist: self.0 }))
    }
    fn hvac(&self, _v: &VehicleConfig, _setup: &HvacSetup, _occupants: u32) -> Result<Box<dyn HvacModel>, SlotLoadError> {
        Ok(Box::new(Off(ModelInfo { name: "off".into(), version: "1".into(), kind: "native".into(), ..ModelInfo::default() })))
    }
}

fn run(t: &TestcaseConfig, twist: Twist) -> Result<RunResult, RunError> {
    Simulation::new(&vehicle(CAR), t, &Slots(twist)).unwrap().run(Recorder::in_memory(), &mut |_, _| {})
}

fn books_close(r: &RunResult) {
    let [road, dc] = r.ledger.balance_residuals();
    assert!(road < 1e-12 && dc < 1e-12, "residuals {road:e} {dc:e}");
}

#[test]
fn zero_charge_acceptance_gets_no_regen_and_the_friction_brakes_take_it() {
    let r = run(&testcase(WLTC), Twist::Limits { discharge_w: 1e9, charge_w: 0.0 }).unwrap();
    let l = &r.ledger;
    assert_eq!(l.regen_j, 0.0);
    assert_eq!(r.rows.last().unwrap().energy.regen_wh, 0.0);
    assert!(l.regen_limited_j > 1e5, "{}", l.regen_limited_j);
    assert_eq!((l.regen_refused_j, l.regen_path_loss_j), (0.0, 0.0));
    assert!((l.friction_brake_j - l.wheel_braking_j).abs() <= 1e-12 * l.wheel_braking_j, "{} vs {}", l.friction_brake_j, l.wheel_braking_j);
    assert!(r.rows.iter().all(|row| row.bus.p_regen_w == 0.0 && row.bus.p_batt_w >= -1e-9));
    assert!(r.warnings.iter().any(|w| w.contains("charge limit cut") && w.contains("friction brakes")), "{:?}", r.warnings);
    books_close(&r);
    // The same pack with its own limits recovers energy: the limit did it.
    let free = run(&testcase(WLTC), Twist::Heat(0.0)).unwrap();
    assert!(free.ledger.regen_j > 1e5);
}

#[test]
fn a_discharge_limit_below_the_drive_demand_is_booked_as_battery_limited_traction() {
    let cap_w = 10e3;
    let r = run(&testcase(WLTC), Twist::Limits { discharge_w: cap_w, charge_w: 1e9 }).unwrap();
    let l = &r.ledger;
    assert!(l.traction_limited_j > 1e5 && l.traction_limited_s > 10.0, "{} J over {} s", l.traction_limited_j, l.traction_limited_s);
    assert_eq!(l.unserved_j, 0.0);
    assert!(r.rows.iter().all(|row| row.bus.p_drive_w <= cap_w * (1.0 + 1e-12)));
    assert!(r.warnings.iter().any(|w| w.contains("discharge limit cut traction")), "{:?}", r.warnings);
    // The envelope's shortfall is its own account: this motor has headroom.
    assert_eq!(l.traction_short_j, 0.0);
    books_close(&r);
}

#[test]
fn a_battery_that_delivers_half_within_its_limits_stops_the_run_naming_its_call() {
    let t = testcase("route:\n  mode: parametric\n  distance_km: 5\n  target_speed_kmh: 90\n");
    let e = run(&t, Twist::HalfDelivery).unwrap_err();
    assert_eq!((e.slot, e.call), ("battery", 1));
    let text = e.to_string();
    assert!(text.starts_with("battery model `rint` "), "{text}");
    assert!(text.contains("failed on its call 1 (t = 0.4 s, engine step 4)"), "{text}");
    assert!(text.contains("W asked within its stated limits"), "{text}");
}

#[test]
fn stated_heat_drives_the_pack_trend_by_its_closed_form() {
    let q_w = 2000.0;
    let t = testcase("route:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 0\nsimulation:\n  max_duration_s: 600\n");
    let v = vehicle(CAR);
    let sim = Simulation::new(&v, &t, &Slots(Twist::Heat(q_w))).unwrap();
    let (dt_w, amb) = (sim.plan().dt_s * f64::from(sim.plan().rates.thermal.get()), sim.plan().ambient_k);
    let th = sim.plan().thermal;
    let r = sim.run(Recorder::in_memory(), &mut |_, _| {}).unwrap();
    // Explicit Euler of dT/dt = (T_amb − T)/τ + q·gain from T_amb.
    let windows = (r.steps as f64 * r.dt_s / dt_w).round() as i32;
    let rise_k = q_w * th.battery_heat_gain_k_per_j * th.battery_tau_s * (1.0 - (1.0 - dt_w / th.battery_tau_s).powi(windows));
    let got_k = r.last().t_batt_k - amb;
    assert!((got_k - rise_k).abs() <= 1e-9 * rise_k, "{got_k} vs {rise_k}");
    // Standing still the engine's own estimate gives no heat at all (the
    // window means of a constant temperature round in the last digits).
    let own = run(&t, Twist::Limits { discharge_w: 1e9, charge_w: 1e9 }).unwrap();
    assert!((own.last().t_batt_k - amb).abs() < 1e-9, "{}", own.last().t_batt_k);
}

#[test]
fn native_packs_keep_their_promises_to_the_end_of_a_range_test() {
    for model in ["rint", "ecm_2rc"] {
        let v = vehicle(&CAR.replace("model: rint", &format!("model: {model}")).replace("capacity_kwh: 60", "capacity_kwh: 8"));
        let t = testcase(&format!("{WLTC}  range_test: true\n"));
        let r = Simulation::new(&v, &t, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap_or_else(|e| panic!("{model}: {e}"));
        assert_eq!(r.stop, StopReason::SocMin, "{model}");
        let [road, dc] = r.ledger.balance_residuals();
        assert!(road < 1e-9 && dc < 1e-9, "{model}: {road:e} {dc:e}");
    }
}
