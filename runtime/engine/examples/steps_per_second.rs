//! Quick engine-only throughput check without building the CLI:
//! `cargo run --release -p vehron-engine --example steps_per_second`.
//! The full suite (wasm slots, case package) is `cargo bench --bench suite`.

use std::path::Path;
use std::time::Instant;
use vehron_config::{load_testcase, load_vehicle, Filesystem};
use vehron_engine::{NativeSlots, Simulation};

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
}
