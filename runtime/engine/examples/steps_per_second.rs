//! Quick engine-only throughput check without building the CLI:
//! `cargo run --release -p vehron-engine --example steps_per_second`.
//! The full suite (wasm slots, case package) is `cargo bench --bench suite`.

use std::path::Path;
use std::time::Instant;
use vehron_config::{load_testcase, load_vehicle, Filesystem};
use vehron_core::{MotorInput, MotorModel};
use vehron_engine::{NativeSlots, Simulation, SlotFactory};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let fs = Filesystem { packaged: None };
    let v = load_vehicle(&root.join("tests/fixtures/bench_sedan.yaml"), &fs).unwrap();
    let t = load_testcase(&root.join("tests/fixtures/bench_wltc.yaml"), &fs).unwrap();
    let mut times = Vec::new();
    let mut steps = 0;
    for _ in 0..51 {
        let start = Instant::now();
        let r = Simulation::new(&v, &t, &NativeSlots).unwrap().run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap();
        times.push(start.elapsed().as_secs_f64());
        steps = r.steps;
        std::hint::black_box(&r);
    }
    times.sort_by(f64::total_cmp);
    let m = times[times.len() / 2];
    println!("{steps} steps, median {:.3} ms, {:.2} M steps/s", m * 1e3, steps as f64 / m / 1e6);
    motor_slot_cost(&v, &t);
}

/// The motor slot's own cost: the native twin called through the trait
/// object the engine holds, over a sweep of operating points.
fn motor_slot_cost(v: &vehron_config::VehicleConfig, t: &vehron_config::TestcaseConfig) {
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
