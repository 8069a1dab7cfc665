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
use vehron_config::{parse_testcase, parse_vehicle, Filesystem, TestcaseConfig};
use vehron_sweep::{CaseSource, PreparedCase, RunOptions, Shard, SweepIdentity, SweptValue, SyncPolicy};

const FS: Filesystem<'static> = Filesystem { packaged: None };

fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources")
}

struct Grid {
    vehicle: String,
    testcase: TestcaseConfig,
    n: u64,
    names: Vec<String>,
}

impl Grid {
    fn values(&self, index: u64) -> (f64, f64) {
        let side = 100;
        (1500.0 + 10.0 * (index / side % side) as f64, 10.0 * (index % side) as f64)
    }
}

impl CaseSource for Grid {
    fn len(&self) -> u64 {
        self.n
    }
    fn parameter_names(&self) -> &[String] {
        &self.names
    }
    fn prepare(&self, index: u64) -> Result<PreparedCase, String> {
        let (m, a) = self.values(index);
        let text = self.vehicle.replace("mass_kg: 1925.0", &format!("mass_kg: {m:?}")).replace("other_w: 0.0", &format!("other_w: {a:?}"));
        let vehicle = parse_vehicle(text.as_bytes(), "case_a.yaml", &resources().join("vehicles"), &FS).map_err(|e| e.to_string())?;
        Ok(PreparedCase {
            index,
            id: format!("case-{index:05}"),
            vehicle_label: "case_a".into(),
            testcase_label: "wltc_class3b".into(),
            values: vec![SweptValue::Number(m), SweptValue::Number(a)],
            vehicle,
            testcase: self.testcase.clone(),
        })
    }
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
    let vehicle = std::fs::read_to_string(resources().join("vehicles/case_a_compact_fastback_84kwh.yaml")).unwrap();
    let tc = std::fs::read(resources().join("testcases/wltc_class3b.yaml")).unwrap();
    let testcase = parse_testcase(&tc, "wltc_class3b.yaml", &resources().join("testcases"), &FS).unwrap();
    let id = SweepIdentity { spec: serde_json::json!({"bench": "wltc 100x100"}), inputs: vec![], program_version: env!("CARGO_PKG_VERSION").into() };
    let tmp = std::env::temp_dir().join(format!("vehron-sweep-bench-{}", std::process::id()));
    let mut md = String::from(
        "| sweep (WLTC class 3b, dt 0.1 s, summary only, 2 threads) | cases | wall s | cases/s | M steps/s | CPU s | cases per CPU s | peak RSS MB |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut last = None;
    for n in [1_000u64, 10_000] {
        let grid = Grid { vehicle: vehicle.clone(), testcase: testcase.clone(), n, names: vec!["vehicle.mass_kg".into(), "aux_loads.other_w".into()] };
        let dir = tmp.join(n.to_string());
        let opts = RunOptions { output: &dir, jobs: 2, shard: Shard::ALL, identity: &id, sync: SyncPolicy::default(), packages: vehron_sweep::Packages::None, timeseries: false };
        let (t, cpu0) = (Instant::now(), cpu_s());
        let report = vehron_sweep::run(&grid, &opts, &native, &mut |_, _| {}).unwrap();
        let wall = t.elapsed().as_secs_f64();
        assert_eq!(report.counts.ok, n, "every bench case runs");
        let (rss, cpu) = (peak_rss_mb(), cpu_s() - cpu0);
        md.push_str(&format!("| {n} cases, 100-step grid | {n} | {wall:.2} | {:.0} | {:.1} | {cpu:.1} | {:.0} | {rss:.0} |\n", n as f64 / wall, n as f64 * 18_000.0 / wall / 1e6, n as f64 / cpu));
        last = Some((report, wall));
        let _ = std::fs::remove_dir_all(&dir);
    }
    // Memory against the case count: the tables stream through bounded
    // Parquet row groups, so 20 times the cases must not need 20 times
    // the memory. Short cases, so the count is large and the run quick.
    let hw = std::fs::read_to_string(resources().join("testcases/flat_highway_100kmh_25km.yaml")).unwrap();
    let hw = hw.replace("distance_km: 25.0", "distance_km: 0.2").replace("dt_s: 0.1", "dt_s: 1.0");
    let short = parse_testcase(hw.as_bytes(), "flat_highway.yaml", &resources().join("testcases"), &FS).unwrap();
    md.push_str("\n| memory against the case count (0.2 km of flat highway at dt 1 s, 2 threads) | cases | wall s | peak RSS MB so far |\n|---|---|---|---|\n");
    for n in [10_000u64, 1_000_000] {
        let grid = Grid { vehicle: vehicle.clone(), testcase: short.clone(), n, names: vec!["vehicle.mass_kg".into(), "aux_loads.other_w".into()] };
        let dir = tmp.join(format!("short-{n}"));
        let opts = RunOptions { output: &dir, jobs: 2, shard: Shard::ALL, identity: &id, sync: SyncPolicy::default(), packages: vehron_sweep::Packages::None, timeseries: false };
        let t = Instant::now();
        let report = vehron_sweep::run(&grid, &opts, &native, &mut |_, _| {}).unwrap();
        assert_eq!(report.counts.ok, n, "every bench case runs");
        md.push_str(&format!("| {n} short cases | {n} | {:.2} | {:.0} |\n", t.elapsed().as_secs_f64(), peak_rss_mb()));
        let _ = std::fs::remove_dir_all(&dir);
    }
    let (r, wall) = last.unwrap();
    let t = r.timings;
    md.push_str("\nWhere the 10 000-case sweep's time went (per-case stages summed over both threads, so halve them for their share of the wall time):\n\n| stage | s |\n|---|---|\n");
    for (name, s) in [
        ("prepare (YAML load of the varied vehicle, testcase clone)", t.prepare_s),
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
