//! The engine's last line of defence: a model whose numbers go NaN or
//! infinite, although its inputs passed every load-time bound, stops the
//! run with a located error instead of writing NaN rows and `null`s.
//! Load-time bounds leave no native input that does this, so these
//! slots misbehave on purpose.

use std::path::Path;
use vehron_config::*;
use vehron_core::slots::SlotLoadError;
use vehron_core::*;
use vehron_engine::plan::native_battery;
use vehron_engine::*;

const CAR: &str = "vehicle:\n  name: t\n  mass_kg: 1500\n  frontal_area_m2: 2.0\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\nbattery:\n  model: rint\n  capacity_kwh: 60\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.05\n  soc_init: 0.9\nmotor:\n  peak_power_kw: 150\n  peak_torque_nm: 300\n  max_speed_rpm: 15000\n";
const TRIP: &str = "testcase:\n  name: t\nroute:\n  mode: parametric\n  distance_km: 1\n  target_speed_kmh: 50\n";

/// How the wrapped pack misbehaves from its `from_step`-th step on.
#[derive(Clone, Copy)]
enum Fault {
    /// Its one model channel reads NaN (channels are not range-checked).
    NanChannel,
    /// A finite but absurd current whose power overflows to infinity.
    HugeCurrent,
}

struct Faulty {
    inner: Box<dyn BatteryModel>,
    info: ModelInfo,
    fault: Fault,
    steps: u32,
    from_step: u32,
}

impl BatteryModel for Faulty {
    fn info(&self) -> &ModelInfo {
        &self.info
    }
    fn initial(&self) -> BatteryOutput {
        self.inner.initial()
    }
    fn step(&mut self, input: &BatteryInput, channels: &mut [f64]) -> Result<BatteryOutput, SlotError> {
        self.steps += 1;
        let mut inner_channels = vec![0.0; self.inner.info().channels.len()];
        let mut out = self.inner.step(input, &mut inner_channels)?;
        if matches!(self.fault, Fault::HugeCurrent) && self.steps >= self.from_step {
            out.current_a = 1e307;
        }
        channels[0] = if matches!(self.fault, Fault::NanChannel) && self.steps >= self.from_step { f64::NAN } else { 1.0 };
        Ok(out)
    }
}

struct FaultySlots(Fault);

impl SlotFactory for FaultySlots {
    fn battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError> {
        let info = ModelInfo { name: "faulty".into(), version: "9.9".into(), channels: vec![ChannelSpec::new("probe", "V")], kind: "native".into(), ..ModelInfo::default() };
        Ok(Box::new(Faulty { inner: native_battery(v, setup).unwrap(), info, fault: self.0, steps: 0, from_step: 3 }))
    }
    fn hvac(&self, v: &VehicleConfig, setup: &HvacSetup, occupants: u32) -> Result<Box<dyn HvacModel>, SlotLoadError> {
        NativeSlots.hvac(v, setup, occupants)
    }
}

fn run_with(fault: Fault, recorder: Recorder<'_>) -> Result<RunResult, RunError> {
    let fs = Filesystem { packaged: None };
    let v = parse_vehicle(CAR.as_bytes(), "car.yaml", Path::new(""), &fs).unwrap();
    let t = parse_testcase(TRIP.as_bytes(), "t.yaml", Path::new(""), &fs).unwrap();
    Simulation::new(&v, &t, &FaultySlots(fault)).unwrap().run(recorder, &mut |_, _| {})
}

fn run(fault: Fault) -> Result<RunResult, RunError> {
    run_with(fault, Recorder::in_memory())
}

#[test]
fn a_summary_only_run_stops_at_the_same_step_with_the_same_error() {
    // The summary-only loop builds no rows and no running totals, so its
    // check reads the books' accounts instead: the stop must not move.
    for fault in [Fault::NanChannel, Fault::HugeCurrent] {
        assert_eq!(run_with(fault, Recorder::none()).unwrap_err(), run(fault).unwrap_err());
    }
}

#[test]
fn a_nan_model_channel_stops_the_run_at_its_step() {
    let e = run(Fault::NanChannel).unwrap_err();
    // The battery steps every 5 master steps; its third step closes at step 14.
    assert_eq!((e.slot, e.model.as_str(), e.tick), ("battery", "`faulty` 9.9", 14));
    assert!((e.time_s - 1.4).abs() < 1e-9, "{}", e.time_s);
    let text = e.to_string();
    assert_eq!(e.call, 3);
    assert!(text.contains("battery model `faulty` 9.9 failed on its call 3 (t = 1.4 s, engine step 14)"), "{text}");
    assert!(text.contains("battery.probe_V became NaN, expected a finite number"), "{text}");
}

#[test]
fn an_overflowing_current_stops_the_run_naming_the_battery_channel() {
    let e = run(Fault::HugeCurrent).unwrap_err();
    assert_eq!((e.slot, e.tick), ("battery", 14));
    assert!(e.to_string().contains("p_batt_w became inf"), "{e}");
}

#[test]
fn an_honest_pack_runs_to_the_end() {
    struct Honest;
    impl SlotFactory for Honest {
        fn battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError> {
            NativeSlots.battery(v, setup)
        }
        fn hvac(&self, v: &VehicleConfig, setup: &HvacSetup, occupants: u32) -> Result<Box<dyn HvacModel>, SlotLoadError> {
            NativeSlots.hvac(v, setup, occupants)
        }
    }
    let fs = Filesystem { packaged: None };
    let v = parse_vehicle(CAR.as_bytes(), "car.yaml", Path::new(""), &fs).unwrap();
    let t = parse_testcase(TRIP.as_bytes(), "t.yaml", Path::new(""), &fs).unwrap();
    let r = Simulation::new(&v, &t, &Honest).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap();
    assert_eq!(r.stop, StopReason::DistanceReached);
}
