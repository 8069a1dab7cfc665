//! Time to validate and prepare the cases of the benchmark sweep:
//! a 100 × 100 grid over two parameters of one vehicle against WLTC
//! class 3b. `cargo bench -p vehron-sweep --bench prepare` prints the
//! figures; the target is at most 100 µs per case (10 000 cases
//! validated in at most 1 s). Measured on the shared 2-core machine,
//! 2026-12-23: validation 43–78 µs per case (60 µs with the engine's
//! Plan::new as pair check), prepare 36–78 µs per case, of which the
//! loader itself is about 22 µs and cloning the testcase 11 µs.

use std::path::Path;
use std::time::Instant;
use vehron_config::Filesystem;
use vehron_sweep::{CaseSource, Sweep};

fn main() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("the repository");
    let dir = std::env::temp_dir().join(format!("vehron-sweep-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let spec = format!(
        "sweep:\n  name: bench-100x100\n  vehicles: [\"{}\"]\n  testcases: [\"{}\"]\n  parameters:\n    battery.capacity_kwh: {{from: 60, to: 99, n: 100}}\n    vehicle.mass_kg: {{from: 1700, to: 2195, step: 5}}\n",
        repo.join("resources/vehicles/case_a_compact_fastback_84kwh.yaml").display(),
        repo.join("resources/testcases/wltc_class3b.yaml").display()
    );
    let path = dir.join("bench.yaml");
    std::fs::write(&path, spec).expect("the sweep file");
    let fs = Filesystem { packaged: None };

    let start = Instant::now();
    let sweep = Sweep::load(&path, &fs).expect("the bench sweep loads");
    let load_s = start.elapsed().as_secs_f64();
    let n = sweep.len();
    assert_eq!(n, 10_000);

    let start = Instant::now();
    let plan = |v: &vehron_config::VehicleConfig, t: &vehron_config::TestcaseConfig| vehron_engine::Plan::new(v, t).map(|_| ());
    Sweep::load_checked(&path, &fs, &plan).expect("every pair plans");
    let checked_s = start.elapsed().as_secs_f64();

    let runs = 3;
    let mut best_s = f64::INFINITY;
    for _ in 0..runs {
        let start = Instant::now();
        for i in 0..n {
            std::hint::black_box(sweep.prepare(i).expect("a validated case"));
        }
        best_s = best_s.min(start.elapsed().as_secs_f64());
    }
    println!("sweep load + validation of {n} cases: {:.3} s ({:.1} µs per case)", load_s, load_s / n as f64 * 1e6);
    println!("the same with the engine's Plan::new as pair check: {:.3} s ({:.1} µs per case)", checked_s, checked_s / n as f64 * 1e6);
    println!("prepare, one thread, best of {runs}: {:.3} s ({:.1} µs per case)", best_s, best_s / n as f64 * 1e6);
    let _ = std::fs::remove_dir_all(&dir);
}
