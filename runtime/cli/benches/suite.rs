//! The benchmark suite, one run: `cargo bench --bench suite`.
//!
//! Steps per second on the real WLTC class 3b (1800 s at dt 0.1 s =
//! 18 000 steps, time series recorded) for the native stack with Rint, ECM
//! and the efficiency-map motor; the same with the battery and HVAC slots
//! served by the example WebAssembly components; the summary-only path a
//! sweep runs (`Recorder::none`) and the cost of building a run; the cost
//! of one slot call; a cached component load; and a whole `vehron run`
//! writing its case package. Medians over repeated runs. Writes
//! docs/performance.md.
//!
//! `cargo bench --bench suite -- engine` runs the native engine rows only
//! and prints them without touching docs/performance.md (for quick
//! comparisons while working on the loop).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use vehron_cli::slots::Slots;
use vehron_config::{parse_vehicle, Filesystem, TestcaseConfig, VehicleConfig};
use vehron_core::slots::{MotorInput, MotorModel, MotorSetup};
use vehron_core::{BatteryInput, BatteryModel, BatterySetup, HvacSetup};
use vehron_engine::plan::native_battery;
use vehron_engine::{NativeSlots, Simulation};
use vehron_wasm_host::Host;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn fs() -> Filesystem<'static> {
    Filesystem { packaged: None }
}

fn testcase() -> TestcaseConfig {
    vehron_config::load_testcase(&root().join("tests/fixtures/bench_wltc.yaml"), &fs()).expect("bench testcase")
}

fn vehicle(battery: &str, extra: &str) -> VehicleConfig {
    let base = std::fs::read_to_string(root().join("tests/fixtures/bench_sedan.yaml")).unwrap();
    let text = base.replace("  model: rint\n", battery).replace("motor:\n", &format!("motor:\n{}", if extra.starts_with("  model: efficiency_map") { extra } else { "" }))
        + if extra.starts_with("hvac:") { extra } else { "" };
    parse_vehicle(text.as_bytes(), "bench_sedan.yaml", &root().join("tests/fixtures"), &fs()).expect("bench vehicle")
}

/// The bench sedan with its `motor:` served by a component.
fn with_wasm_motor(mut v: VehicleConfig, file: &str) -> VehicleConfig {
    let text = std::fs::read_to_string(root().join("tests/fixtures/bench_sedan.yaml")).unwrap();
    let text = text.replace("motor:\n", &format!("motor:\n  model: wasm\n  wasm_file: {file}\n"));
    let w = parse_vehicle(text.as_bytes(), "bench_sedan.yaml", &root().join("tests/fixtures"), &fs()).expect("bench vehicle with a wasm motor");
    v.motor_choice = w.motor_choice;
    v.motor = w.motor;
    v.inputs = w.inputs;
    v
}

fn model(name: &str) -> String {
    let shipped = root().join("resources/models").join(name);
    let p = if shipped.is_file() { shipped } else { root().join("guest-models/out").join(name) };
    assert!(p.is_file(), "{} missing: run `bash scripts/test.sh` or the guest build", p.display());
    p.display().to_string()
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Median seconds of `f` over `n` runs after two warm-ups.
fn time(n: usize, mut f: impl FnMut()) -> f64 {
    f();
    f();
    median(
        (0..n)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// A packaged vehicle or testcase, loaded as `vehron run` loads its file.
fn packaged_vehicle(name: &str) -> VehicleConfig {
    vehron_config::load_vehicle(&root().join("resources/vehicles").join(format!("{name}.yaml")), &fs()).expect("packaged vehicle")
}

fn packaged_testcase(name: &str) -> TestcaseConfig {
    vehron_config::load_testcase(&root().join("resources/testcases").join(format!("{name}.yaml")), &fs()).expect("packaged testcase")
}

/// Median seconds of a summary-only run (the plan built outside the
/// timing) and its step count, over `n` runs.
fn summary_only(v: &VehicleConfig, t: &TestcaseConfig, n: usize) -> (f64, u64) {
    let mut steps = 0;
    let secs = median(
        (0..n)
            .map(|_| {
                let sim = Simulation::new(v, t, &NativeSlots).unwrap();
                let start = Instant::now();
                let r = sim.run(vehron_engine::Recorder::none(), &mut |_, _| {}).unwrap();
                let s = start.elapsed().as_secs_f64();
                steps = r.steps;
                std::hint::black_box(&r);
                s
            })
            .collect(),
    );
    (secs, steps)
}

/// Median seconds for four variants of `a` (masses 1700–2300 kg) run in
/// lock-step by the lane engine, building each case included, and the
/// case-steps they ran, over `n` groups.
fn lane_group(a: &VehicleConfig, t: &TestcaseConfig, n: usize) -> (f64, u64) {
    let cases: Vec<VehicleConfig> = [1700.0, 1900.0, 2100.0, 2300.0]
        .into_iter()
        .map(|mass_kg| {
            let mut v = a.clone();
            v.body.mass_kg = mass_kg;
            v
        })
        .collect();
    let refs: Vec<&VehicleConfig> = cases.iter().collect();
    let mut steps = 0;
    let secs = time(n, || {
        steps = vehron_engine::sim::lanes::run_cases(&refs, t, &NativeSlots).into_iter().map(|r| r.expect("builds").expect("runs").steps).sum::<u64>();
    });
    (secs, steps)
}

/// The summary-only table: the loop a sweep runs once per case, and the
/// plan building it runs as often.
fn summary_table(out: &mut dyn FnMut(String), recorded: &[(String, f64)], cases: &[(&str, VehicleConfig)], t: &TestcaseConfig) {
    out("| summary only (Recorder::none), WLTC class 3b, 18 000 steps | median ms | M steps/s | vs recorded |".into());
    out("|---|---|---|---|".into());
    for (name, v) in cases.iter().take(3) {
        let (secs, steps) = summary_only(v, t, 101);
        let rec = recorded.iter().find(|(n, _)| n == name).map_or(f64::NAN, |r| r.1);
        out(format!("| {name} | {:.3} | {:.2} | {:.2}× |", secs * 1e3, steps as f64 / secs / 1e6, secs / rec));
    }
    let (a, wltc) = (packaged_vehicle("case_a_compact_fastback_84kwh"), packaged_testcase("wltc_class3b"));
    let (run_s, steps) = summary_only(&a, &wltc, 101);
    out(format!("| packaged case_a_compact_fastback_84kwh × wltc_class3b (Rint, analytical motor, cabin HVAC) | {:.3} | {:.2} | — |", run_s * 1e3, steps as f64 / run_s / 1e6));
    let (lane_s, lane_steps) = lane_group(&a, &wltc, 51);
    out(format!(
        "| lane engine (a sweep's path): four case-A masses in lock-step, builds included, per case | {:.3} | {:.2} (case-steps) | {:.2}× the scalar case A |",
        lane_s * 1e3 / 4.0,
        lane_steps as f64 / lane_s / 1e6,
        lane_s / 4.0 / run_s
    ));
    out(String::new());
    out("| building a run (`Simulation::new`: plan and native slots) | median µs |".into());
    out("|---|---|".into());
    let build = |v: &VehicleConfig, t: &TestcaseConfig| {
        time(101, || {
            std::hint::black_box(Simulation::new(v, t, &NativeSlots).unwrap());
        })
    };
    let new_s = build(&a, &wltc);
    out(format!("| packaged case A × wltc_class3b | {:.1} |", new_s * 1e6));
    out(format!("| bench sedan × bench WLTC | {:.1} |", build(&cases[0].1, t) * 1e6));
    out(format!("| per case, case A: build + summary-only run | {:.1} |", (new_s + run_s) * 1e6));
}

fn main() {
    let engine_only = std::env::args().skip(1).any(|a| a == "engine");
    let t = testcase();
    let cache = std::env::temp_dir().join(format!("vehron-bench-cache-{}", std::process::id()));
    let host = Host::new().unwrap().with_cache_dir(Some(cache.clone()));
    let slots = Slots::with_host(Host::new().unwrap().with_cache_dir(Some(cache.clone())));
    let mut md = String::new();
    let mut out = |line: String| {
        println!("{line}");
        md.push_str(&line);
        md.push('\n');
    };
    out("| run (WLTC class 3b, 18 000 steps, time series recorded) | median ms | M steps/s | vs native Rint |".into());
    out("|---|---|---|---|".into());
    let ecm = model("ecm_2rc_battery.wasm");
    let rint_c = model("rint_c_battery.wasm");
    let hp = model("heat_pump_hvac.wasm");
    let go = model("thermostat_go_hvac.wasm");
    let (ecm2, rint_c2, hp2, go2, motor2) =
        (model("ecm_2rc_battery_v0_2.wasm"), model("rint_c_battery_v0_2.wasm"), model("heat_pump_hvac_v0_2.wasm"), model("thermostat_go_hvac_v0_2.wasm"), model("traction_motor.wasm"));
    let map = "  model: efficiency_map\n  map_file: pmsm_150kw_map.csv\n".to_string();
    let cases: Vec<(&str, VehicleConfig)> = vec![
        ("native: Rint, analytical motor, cabin HVAC", vehicle("  model: rint\n", "")),
        ("native: ECM 2RC", vehicle("  model: ecm_2rc\n", "")),
        ("native: Rint, efficiency-map motor", vehicle("  model: rint\n", &map)),
    ];
    let wasm_cases: Vec<(&str, VehicleConfig)> = vec![
        ("wasm: C Rint battery", vehicle(&format!("  model: wasm\n  wasm_file: {rint_c}\n"), "")),
        ("wasm: Rust ECM battery", vehicle(&format!("  model: wasm\n  wasm_file: {ecm}\n"), "")),
        ("wasm: Rust ECM battery + Rust heat-pump HVAC", vehicle(&format!("  model: wasm\n  wasm_file: {ecm}\n"), &format!("hvac:\n  model: wasm\n  wasm_file: {hp}\n"))),
        ("wasm: C Rint battery + Go thermostat HVAC", vehicle(&format!("  model: wasm\n  wasm_file: {rint_c}\n"), &format!("hvac:\n  model: wasm\n  wasm_file: {go}\n"))),
        ("wasm 0.2: Rust ECM battery + Rust heat-pump HVAC", vehicle(&format!("  model: wasm\n  wasm_file: {ecm2}\n"), &format!("hvac:\n  model: wasm\n  wasm_file: {hp2}\n"))),
        ("wasm 0.2: C Rint battery + Go thermostat HVAC", vehicle(&format!("  model: wasm\n  wasm_file: {rint_c2}\n"), &format!("hvac:\n  model: wasm\n  wasm_file: {go2}\n"))),
        ("wasm 0.2: Rust traction motor (divisor 1), native battery and HVAC", with_wasm_motor(vehicle("  model: rint\n", ""), &motor2)),
    ];
    let mut base = 0.0;
    let mut by_name = Vec::new();
    let recorded: Vec<&(&str, VehicleConfig)> = if engine_only { cases.iter().collect() } else { cases.iter().chain(&wasm_cases).collect() };
    for (name, v) in recorded {
        let mut steps = 0;
        // Model loading is timed separately below; here only the run.
        let secs = median(
            (0..31)
                .map(|_| {
                    let sim = Simulation::new(v, &t, &slots).unwrap();
                    let start = Instant::now();
                    let r = sim.run(vehron_engine::Recorder::in_memory(), &mut |_, _| {}).unwrap();
                    let s = start.elapsed().as_secs_f64();
                    steps = r.steps;
                    std::hint::black_box(&r);
                    s
                })
                .collect(),
        );
        if base == 0.0 {
            base = secs;
        }
        by_name.push((name.to_string(), secs));
        out(format!("| {name} | {:.3} | {:.2} | {:.2}× |", secs * 1e3, steps as f64 / secs / 1e6, secs / base));
    }
    out(String::new());
    summary_table(&mut out, &by_name, &cases, &t);
    if engine_only {
        return;
    }

    out(String::new());
    out("| slot call | ns per call (median of 200 000) |".into());
    out("|---|---|".into());
    let setup = BatterySetup {
        capacity_ah: 175.0,
        nominal_voltage_v: 400.0,
        internal_resistance_ohm: 0.07,
        soc_init: 0.9,
        soc_min: 0.05,
        soc_max: 0.98,
        max_charge_current_a: 350.0,
        max_discharge_current_a: 700.0,
        ambient_temp_k: 296.15,
        dt_s: 0.5,
    };
    // The 0.2 test guests, when the fixtures are built (one call per
    // window, channels in the result).
    let fixture = |name: &str| Some(root().join("guest-models/out/fixtures").join(name)).filter(|p| p.is_file()).map(|p| p.display().to_string());
    let mut batteries = vec![
        ("Rust ECM battery step, 0.1 (wasm, step + channels: two calls)", ecm.clone()),
        ("C Rint battery step, 0.1 (wasm)", rint_c.clone()),
        ("Rust ECM battery step, 0.2 (wasm, one call with channels)", ecm2.clone()),
        ("C Rint battery step, 0.2 (wasm)", rint_c2.clone()),
    ];
    batteries.extend(fixture("v0_2_battery_table.wasm").map(|f| ("Rint battery step, WIT 0.2 test guest (wasm)", f)));
    for (name, file) in &batteries {
        let bytes = std::fs::read(file).unwrap();
        let mut b = host.load_battery(&bytes, file, &setup, &[]).unwrap();
        let mut ch = vec![0.0; b.info().channels.len()];
        let input = BatteryInput { dt_s: 0.5, power_demand_w: 10e3, ambient_temp_k: 296.15, pack_temp_k: 296.15, plugged_in: false };
        let n = 200_000;
        let secs = time(5, || {
            for k in 0..n {
                let mut i = input;
                i.power_demand_w = if k % 2 == 0 { 10e3 } else { -5e3 };
                std::hint::black_box(BatteryModel::step(&mut b, &i, &mut ch).unwrap());
            }
        });
        out(format!("| {name} | {:.0} |", secs / n as f64 * 1e9));
    }
    let mut motors: Vec<(&str, String)> = vec![("Rust traction motor step, 0.2 (wasm)", motor2.clone())];
    motors.extend(fixture("v0_2_motor.wasm").map(|f| ("motor step, WIT 0.2 test guest (wasm)", f)));
    for (name, file) in motors {
        let bytes = std::fs::read(&file).unwrap();
        let setup = MotorSetup {
            peak_power_w: 150e3,
            peak_torque_nm: 300.0,
            max_speed_rads: 1675.0,
            base_speed_rads: 500.0,
            max_regen_power_w: 75e3,
            max_regen_torque_nm: 150.0,
            inverter_efficiency: 0.97,
            ambient_temp_k: 296.15,
            dt_s: 0.1,
        };
        let mut m = host.load_motor(&bytes, &file, &setup, &[]).unwrap();
        let mut ch = vec![0.0; m.info().channels.len()];
        let input = MotorInput { dt_s: 0.1, speed_rads: 600.0, torque_request_nm: 120.0, dc_bus_voltage_v: 400.0, motor_temp_k: 330.0, coolant_temp_k: 310.0, ambient_temp_k: 296.15 };
        let n = 200_000;
        let secs = time(5, || {
            for k in 0..n {
                let mut i = input;
                i.torque_request_nm = if k % 2 == 0 { 120.0 } else { -60.0 };
                std::hint::black_box(MotorModel::step(&mut m, &i, &mut ch).unwrap());
            }
        });
        out(format!("| {name} | {:.0} |", secs / n as f64 * 1e9));
    }
    {
        let mut b = native_battery(&cases[1].1, &setup).unwrap();
        let mut ch = vec![0.0; b.info().channels.len()];
        let input = BatteryInput { dt_s: 0.5, power_demand_w: 10e3, ..Default::default() };
        let n = 200_000;
        let secs = time(5, || {
            for k in 0..n {
                let mut i = input;
                i.power_demand_w = if k % 2 == 0 { 10e3 } else { -5e3 };
                std::hint::black_box(b.step(&i, &mut ch).unwrap());
            }
        });
        out(format!("| native ECM battery step | {:.0} |", secs / n as f64 * 1e9));
    }

    out(String::new());
    out("| component load | ms |".into());
    out("|---|---|".into());
    let hvac_setup = HvacSetup { cabin_temp_init_k: 283.15, setpoint_k: 295.15, ambient_temp_k: 273.15, dt_s: 0.5 };
    for file in [&ecm, &go] {
        let bytes = std::fs::read(file).unwrap();
        let load = |h: &Host| match file == &go {
            true => h.load_hvac(&bytes, file, &hvac_setup, &[]).map(|_| ()),
            false => h.load_battery(&bytes, file, &setup, &[]).map(|_| ()),
        };
        let fresh = Host::new().unwrap().with_cache_dir(Some(cache.clone()));
        load(&fresh).expect("loads");
        let secs = time(11, || std::hint::black_box(load(&fresh)).unwrap());
        let name = Path::new(file.as_str()).file_name().unwrap().to_string_lossy().into_owned();
        out(format!("| {name}, cached (second and later loads) | {:.2} |", secs * 1e3));
        // The first load in a new process: the entry is read, hashed and
        // deserialised (the host's own start-up is not counted).
        let mut first = Vec::new();
        for _ in 0..11 {
            let h = Host::new().unwrap().with_cache_dir(Some(cache.clone()));
            let t = Instant::now();
            load(&h).unwrap();
            first.push(t.elapsed().as_secs_f64());
        }
        out(format!("| {name}, cached (first load of a process) | {:.2} |", median(first) * 1e3));
    }

    out(String::new());
    let bin = env!("CARGO_BIN_EXE_vehron");
    let work = std::env::temp_dir().join(format!("vehron-bench-run-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let secs = time(11, || {
        let o = Command::new(bin)
            .args(["run", "--vehicle"])
            .arg(root().join("tests/fixtures/bench_sedan.yaml"))
            .arg("--testcase")
            .arg(root().join("tests/fixtures/bench_wltc.yaml"))
            .args(["--quiet", "--output"])
            .arg(&work)
            // The bench testcase names a packaged cycle by its repository path.
            .arg("--root")
            .arg(root())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    });
    out("| whole `vehron run` (process start, load, 18 000 steps, full case package with 5 plots as PNG+SVG) | median ms |".into());
    out("|---|---|".into());
    out(format!("| release binary, WLTC class 3b at dt 0.1 s | {:.1} |", secs * 1e3));
    let _ = std::fs::remove_dir_all(&work);
    let _ = std::fs::remove_dir_all(&cache);

    let machine = format!(
        "{} cores, {}, {}",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|c| c.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())).unwrap_or_default(),
        std::fs::read_to_string("/proc/loadavg").map(|l| format!("load average at start {}", l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))).unwrap_or_default(),
    );
    let doc = format!(
        "# Performance\n\nGenerated by `cargo bench --bench suite` (do not edit by hand).\n\nMachine: {machine}.\nMedians over repeated runs (31 per engine row, 11 per whole run).\n\nGoals: engine ≥ 10 M steps/s on one core, ≥ 25 M steps/s summary-only (as a sweep runs it); one WIT 0.2 battery call ≤ 250 ns with the guest's work; battery + HVAC from wasm ≤ 2× native (stretch 1.5×); the wasm motor at divisor 1 ≤ 4×; a cached load ≤ 5 ms; a whole `vehron run` with its package ≤ 150 ms.\nReference points: VEHRON 0.2.2 ≈ 30 k steps/s and 2–7 s per CLI run on this class of machine.\nWhole sweeps (10 000 cases, tables, memory): [sweep-performance.md](sweep-performance.md), from `cargo bench -p vehron-sweep --bench sweep`.\nFrom Python (`import vehron`; `vehron.run` against the same run in Rust): [python-performance.md](python-performance.md), from `python/bench/bench.py`.\n\n{md}"
    );
    std::fs::write(root().join("docs/performance.md"), doc).unwrap();
    eprintln!("wrote docs/performance.md");
}
