//! Quick engine-only throughput check without building the CLI:
//! `cargo run --release -p vehron-engine --example steps_per_second`.
//! The full suite (wasm slots, case package) is `cargo bench --bench suite`.
//!
//! Runs the bench sedan with its time series kept in memory, then the
//! summary-only path (`Recorder::none`, as a sweep runs it) on the
//! packaged case A, and the cost of building a run (`Simulation::new`),
//! which a sweep pays once per case.

use std::path::Path;
use std::time::Instant;
use vehron_config::{load_testcase, load_vehicle, Filesystem, TestcaseConfig, VehicleConfig};
use vehron_core::{MotorInput, MotorModel};
use vehron_engine::{NativeSlots, Recorder, Simulation, SlotFactory};

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Median seconds of one run and its step count.
fn time_run(v: &VehicleConfig, t: &TestcaseConfig, n: usize, record: bool) -> (f64, u64) {
    let mut steps = 0;
    let secs = median(
        (0..n)
            .map(|_| {
                let sim = Simulation::new(v, t, &NativeSlots).unwrap();
                let start = Instant::now();
                let r = sim.run(if record { Recorder::in_memory() } else { Recorder::none() }, &mut |_, _| {}).unwrap();
                let s = start.elapsed().as_secs_f64();
                steps = r.steps;
                std::hint::black_box(&r);
                s
            })
            .collect(),
    );
    (secs, steps)
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let fs = Filesystem { packaged: None };
    // `-- profile N`: only N summary-only runs of case A, for `perf`.
    if let Some(n) = std::env::args().skip_while(|a| a != "profile").nth(1).and_then(|n| n.parse::<usize>().ok()) {
        let a = load_vehicle(&root.join("resources/vehicles/case_a_compact_fastback_84kwh.yaml"), &fs).unwrap();
        let wltc = load_testcase(&root.join("resources/testcases/wltc_class3b.yaml"), &fs).unwrap();
        let steps: u64 = (0..n).map(|_| Simulation::new(&a, &wltc, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap().steps).sum();
        println!("{steps} steps");
        return;
    }
    // `-- lanes N` / `-- scalar4 N`: N groups of four case-A variants
    // (mass 1700..2300 kg) through the lane engine, or one by one through
    // the scalar engine, summary-only: the two sides of a lane comparison.
    for mode in ["lanes", "scalar4"] {
        if let Some(n) = std::env::args().skip_while(|a| a != mode).nth(1).and_then(|n| n.parse::<usize>().ok()) {
            let a = load_vehicle(&root.join("resources/vehicles/case_a_compact_fastback_84kwh.yaml"), &fs).unwrap();
            let wltc = load_testcase(&root.join("resources/testcases/wltc_class3b.yaml"), &fs).unwrap();
            let cases: Vec<VehicleConfig> = (0..4)
                .map(|i| {
                    let mut v = a.clone();
                    v.body.mass_kg = 1700.0 + 200.0 * f64::from(i);
                    v
                })
                .collect();
            let refs: Vec<&VehicleConfig> = cases.iter().collect();
            let start = Instant::now();
            let mut steps = 0;
            for _ in 0..n {
                if mode == "lanes" {
                    steps += vehron_engine::sim::lanes::run_cases(&refs, &wltc, &NativeSlots).into_iter().map(|r| r.unwrap().unwrap().steps).sum::<u64>();
                } else {
                    steps += refs.iter().map(|v| Simulation::new(v, &wltc, &NativeSlots).unwrap().run(Recorder::none(), &mut |_, _| {}).unwrap().steps).sum::<u64>();
                }
            }
            let s = start.elapsed().as_secs_f64();
            println!("{mode}: {steps} case-steps, {:.2} M case-steps/s (wall)", steps as f64 / s / 1e6);
            return;
        }
    }
    let v = load_vehicle(&root.join("tests/fixtures/bench_sedan.yaml"), &fs).unwrap();
    let t = load_testcase(&root.join("tests/fixtures/bench_wltc.yaml"), &fs).unwrap();
    let (m, steps) = time_run(&v, &t, 51, true);
    println!("bench sedan, rows in memory: {steps} steps, median {:.3} ms, {:.2} M steps/s", m * 1e3, steps as f64 / m / 1e6);
    let (m, steps) = time_run(&v, &t, 101, false);
    println!("bench sedan, summary only:   {steps} steps, median {:.3} ms, {:.2} M steps/s", m * 1e3, steps as f64 / m / 1e6);
    let a = load_vehicle(&root.join("resources/vehicles/case_a_compact_fastback_84kwh.yaml"), &fs).unwrap();
    let wltc = load_testcase(&root.join("resources/testcases/wltc_class3b.yaml"), &fs).unwrap();
    let (m, steps) = time_run(&a, &wltc, 101, false);
    println!("case A, summary only:        {steps} steps, median {:.3} ms, {:.2} M steps/s", m * 1e3, steps as f64 / m / 1e6);
    let build = median(
        (0..101)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(Simulation::new(&a, &wltc, &NativeSlots).unwrap());
                start.elapsed().as_secs_f64()
            })
            .collect(),
    );
    println!("case A, Simulation::new:     {:.1} µs", build * 1e6);
    motor_slot_cost(&v, &t);
}

/// The motor slot's own cost: the native twin called through the trait
/// object the engine holds, over a sweep of operating points.
fn motor_slot_cost(v: &VehicleConfig, t: &TestcaseConfig) {
    let plan = vehron_engine::Plan::new(v, t).unwrap();
    let mut motor: Box<dyn MotorModel> = NativeSlots.motor(v, &plan.motor_setup).unwrap();
    let max = plan.motor_setup.max_speed_rads;
    let inputs: Vec<MotorInput> = (0..1000).map(|i| MotorInput { speed_rads: max * f64::from(i % 97) / 97.0, torque_request_nm: 4.0 * f64::from(i % 151) - 300.0, ..MotorInput::default() }).collect();
    let mut best = f64::INFINITY;
    for _ in 0..51 {
        let start = Instant::now();
        for _ in 0..100 {
            for input in &inputs {
                std::hint::black_box(motor.step(std::hint::black_box(input), &mut []).unwrap());
            }
        }
        best = best.min(start.elapsed().as_secs_f64() / 1e5);
    }
    println!("motor slot (native twin, dyn call): {:.1} ns per call", best * 1e9);
}
