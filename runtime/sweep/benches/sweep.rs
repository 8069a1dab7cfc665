//! The sweep benchmark: `cargo bench -p vehron-sweep --bench sweep`.
//!
//! 10 000 cases of WLTC class 3b at dt 0.1 s (18 000 steps each, summary
//! only): a 100 × 100 grid over the packaged case A vehicle's mass and
//! one aux load, on 2 threads, journal and both tables included. Prints
//! wall time, cases/s, where the time went, and the peak resident memory
//! after a 1 000-case and after the 10 000-case sweep (the two should be
//! alike: memory must not grow with the case count), then the peak
//! after 10 000 short cases and at the 10^6-case limit. Writes
//! docs/sweep-performance.md.

use std::path::{Path, PathBuf};
use std::time::Instant;
use vehron_config::Filesystem;
use vehron_sweep::{CaseSource, RunOptions, Shard, Sweep, SyncPolicy};

const FS: Filesystem<'static> = Filesystem { packaged: None };

fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources").canonicalize().expect("the resources folder")
}

/// The bench grid as a sweep file, loaded as `vehron sweep` loads one, so
/// every case is prepared by the sweep's own path (the two values set on
/// the base file's parsed tree, then the loader): 100 masses × n/100 aux
/// loads from 0 to under 1 kW against `testcase`.
fn grid(dir: &Path, name: &str, testcase: &Path, n: u64) -> Sweep {
    let vehicle = resources().join("vehicles/case_a_compact_fastback_84kwh.yaml");
    let loads = n / 100;
    let step_w = 1000.0 / loads as f64;
    // to one decimal, as a user would write it (0.1 × 9999 is not 999.9 in binary)
    let top_w = format!("{:.1}", step_w * (loads - 1) as f64);
    let spec = format!(
        "sweep:\n  name: {name}\n  vehicles: [\"{}\"]\n  testcases: [\"{}\"]\n  parameters:\n    vehicle.mass_kg: {{from: 1500, to: 2490, step: 10}}\n    aux_loads.other_w: {{from: 0, to: {top_w}, step: {step_w}}}\n",
        vehicle.display(),
        testcase.display()
    );
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(&path, spec).unwrap();
    let sweep = Sweep::load(&path, &FS).expect("the bench sweep loads");
    assert_eq!(sweep.len(), n);
    sweep
}

/// Runs `sweep` on 2 threads into `dir`, summary only; every case must run.
fn run(sweep: &Sweep, dir: &Path) -> vehron_sweep::RunReport {
    let id = sweep.identity(env!("CARGO_PKG_VERSION"));
    let opts = RunOptions { output: dir, jobs: 2, shard: Shard::ALL, identity: &id, sync: SyncPolicy::default(), packages: vehron_sweep::Packages::None, timeseries: false };
    let report = vehron_sweep::run(sweep, &opts, &native, &mut |_, _| {}).unwrap();
    assert_eq!(report.counts.ok, sweep.len(), "every bench case runs");
    let _ = std::fs::remove_dir_all(dir);
    report
}

fn peak_rss_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status.lines().find_map(|l| l.strip_prefix("VmHWM:")).and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok()).map_or(f64::NAN, |kb| kb / 1024.0)
}

/// CPU seconds this process has used (user + system), from /proc: on a
/// shared machine the wall time says how busy the others were, this
/// says what the sweep cost.
fn cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // fields after the command name (which is in parentheses)
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<f64> = rest.split_whitespace().skip(11).take(2).filter_map(|x| x.parse().ok()).collect();
    if f.len() == 2 {
        (f[0] + f[1]) / 100.0
    } else {
        f64::NAN
    }
}

fn native() -> Box<dyn vehron_engine::SlotFactory> {
    Box::new(vehron_engine::NativeSlots)
}

fn main() {
    let wltc = resources().join("testcases/wltc_class3b.yaml");
    let tmp = std::env::temp_dir().join(format!("vehron-sweep-bench-{}", std::process::id()));
    let mut md = String::from(
        "| sweep (WLTC class 3b, dt 0.1 s, summary only, 2 threads) | cases | wall s | cases/s | M steps/s | CPU s | cases per CPU s | peak RSS MB |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut last = None;
    for n in [1_000u64, 10_000] {
        let sweep = grid(&tmp, &format!("wltc-{n}"), &wltc, n);
        let (t, cpu0) = (Instant::now(), cpu_s());
        let report = run(&sweep, &tmp.join(n.to_string()));
        let wall = t.elapsed().as_secs_f64();
        let (rss, cpu) = (peak_rss_mb(), cpu_s() - cpu0);
        md.push_str(&format!("| {n} cases, 100-step grid | {n} | {wall:.2} | {:.0} | {:.1} | {cpu:.1} | {:.0} | {rss:.0} |\n", n as f64 / wall, n as f64 * 18_000.0 / wall / 1e6, n as f64 / cpu));
        last = Some((report, wall));
    }
    // Memory against the case count: the tables stream through bounded
    // Parquet row groups, so 100 times the cases must not need 100 times
    // the memory. Short cases, so the count is large and the run quick.
    let hw = std::fs::read_to_string(resources().join("testcases/flat_highway_100kmh_25km.yaml")).unwrap();
    let hw = hw.replace("distance_km: 25.0", "distance_km: 0.2").replace("dt_s: 0.1", "dt_s: 1.0");
    let short = tmp.join("short_highway.yaml");
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(&short, hw).unwrap();
    md.push_str("\n| memory against the case count (0.2 km of flat highway at dt 1 s, 2 threads) | cases | wall s | peak RSS MB so far |\n|---|---|---|---|\n");
    for n in [10_000u64, 1_000_000] {
        let sweep = grid(&tmp, &format!("short-{n}"), &short, n);
        let t = Instant::now();
        run(&sweep, &tmp.join(format!("short-{n}")));
        md.push_str(&format!("| {n} short cases | {n} | {:.2} | {:.0} |\n", t.elapsed().as_secs_f64(), peak_rss_mb()));
    }
    let (r, wall) = last.unwrap();
    let t = r.timings;
    md.push_str("\nWhere the 10 000-case sweep's time went (per-case stages summed over both threads, so halve them for their share of the wall time):\n\n| stage | s |\n|---|---|\n");
    for (name, s) in [
        ("prepare (the sweep's overrides set on the parsed vehicle, then the loader; testcase clone)", t.prepare_s),
        ("engine (model setup and 18 000 steps)", t.engine_s),
        ("summary_json and flattening into a row", t.summary_s),
        ("journal (calling thread: encode, write, sync in batches)", t.journal_s),
        ("tables (journal read back, results.csv, results.parquet, sweep.json)", t.tables_s),
        ("wall", wall),
    ] {
        md.push_str(&format!("| {name} | {s:.3} |\n"));
    }
    print!("{md}");
    let _ = std::fs::remove_dir_all(&tmp);
    let doc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/sweep-performance.md");
    // a shared machine's load changes the figures more than any code does: say what it was
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load = load.split_whitespace().next().unwrap_or("?");
    let head = format!("# Sweep performance\n\nWritten by `cargo bench -p vehron-sweep --bench sweep` (release build) on the project's 2-core machine; load average {load} at the end of the run.\n\nGoals: 10 000 cases in ≤ 10 s wall on 2 cores with both tables written (≥ 1 000 cases/s); peak memory ≤ 200 MB and independent of the case count. For scale: FASTSim 3.1 takes about 310 ms per WLTC case at dt 0.1 s on one core.\n\n");
    std::fs::write(doc, format!("{head}{md}")).unwrap();
}
